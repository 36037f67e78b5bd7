#pragma once
// Analytic test surfaces (a library of their own: the tests' and the benches' ground truth, not
// linked into the renderer) with their exact curvature per vertex (CURVATURE.md, "Ground truth"):
// outward normals, convex positive, k1 >= k2, T1 / T2 the directions of k1 / k2. The open Monge
// patches z = f(x, y) are wound counter-clockwise in the xy plane, so their normal points up
// (+z) and a surface bending away from it (z = -(x^2 + y^2)) is convex.
//
// Families (CURVATURE.md, "Metrics"), each seeded (SplitMix64) and the same on every platform:
//   Regular    the surface's natural grid or subdivision;
//   Jittered   every vertex moved on the surface by up to 0.3 of the grid step in each parameter
//              (halved at the corners of a triangle it would fold, so the mesh stays an embedding);
//   Irregular  as many random points (uniform in area where it matters), Delaunay-triangulated
//              (in the parameter plane; the convex hull on a sphere), boundaries sampled evenly;
//   noise      addNormalNoise on any of them.

#include "nprt/preprocess/curvature.hpp"
#include "nprt/preprocess/mesh.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace nprt::surfaces {

using preprocess::Curvature;
using preprocess::Mesh;

struct TestSurface {
  std::string name;
  Mesh mesh;
  std::vector<float> k1, k2;          ///< exact principal curvatures
  std::vector<glm::vec3> t1, t2;      ///< exact principal directions (undefined where umbilic)
  std::vector<glm::vec3> normal;      ///< exact outward unit normal
  std::vector<std::uint8_t> umbilic;  ///< 1 where k1 = k2 (directions undefined)
  std::vector<std::uint8_t> boundary; ///< 1 on the boundary of an open surface
  float curvatureScale = 1.0F;        ///< errors are divided by it: 1/r (sphere, cylinder, torus), else RMS |k|
};

enum class Sampling { Regular, Jittered, Irregular };
Sampling parseSampling(std::string_view name); ///< "regular", "jittered", "irregular"; throws nprt::Error
const char* samplingName(Sampling s);

/// Sphere of radius r: an icosahedron subdivided `levels` times (each halving the edge), projected.
TestSurface sphere(double r, int levels, Sampling sampling = Sampling::Regular, std::uint64_t seed = 1);
/// Ellipsoid x^2/a^2 + y^2/b^2 + z^2/c^2 = 1: the unit sphere's mesh of `levels`, scaled.
TestSurface ellipsoid(double a, double b, double c, int levels, Sampling sampling = Sampling::Regular,
                      std::uint64_t seed = 1);
/// Open cylinder of radius r and height h: `around` x (`along` + 1) vertices.
TestSurface cylinder(double r, double h, int around, int along, Sampling sampling = Sampling::Regular,
                     std::uint64_t seed = 1);
/// Torus ((R + r cos v) cos u, (R + r cos v) sin u, r sin v): nu x nv vertices. `jitter` > 0 moves
/// every vertex on the surface by up to jitter grid steps in u and v; the exact curvature is that
/// of the moved point.
TestSurface torus(double R, double r, int nu, int nv, double jitter = 0.0, std::uint64_t seed = 1);
TestSurface torus(double R, double r, int nu, int nv, Sampling sampling, std::uint64_t seed);
/// Hyperbolic paraboloid z = (x^2 - y^2) / 2 and monkey saddle z = x^3 - 3 x y^2 over [-1, 1]^2,
/// n x n vertices; the monkey saddle has a flat umbilic (k1 = k2 = 0) at the origin.
TestSurface hyperbolicParaboloid(int n, Sampling sampling = Sampling::Regular, std::uint64_t seed = 1);
TestSurface monkeySaddle(int n, Sampling sampling = Sampling::Regular, std::uint64_t seed = 1);

/// Line drawings' ground truth (tests/test_lines.cpp), over [-1, 1]^2, n x n vertices:
/// the bump z = height exp(-r^2 / (2 sigma^2)), whose radial curvature vanishes on the circle
/// r = sigma (the profile's inflection: a suggestive contour seen from above its axis); and the
/// corrugation z = amplitude cos(frequency x), with ridges on its crests (x = 2 pi k / frequency)
/// and valleys in its troughs.
TestSurface gaussianBump(int n, double height, double sigma, Sampling sampling = Sampling::Regular,
                         std::uint64_t seed = 1);
TestSurface corrugated(int n, double amplitude, double frequency, Sampling sampling = Sampling::Regular,
                       std::uint64_t seed = 1);

/// The benchmark's surfaces by name ("sphere", "ellipsoid", "cylinder", "torus",
/// "hyperbolic-paraboloid", "monkey-saddle") at resolution `level` = 0, 1, 2, ... (each halving
/// the edge; level 2 is about 10-16k vertices). Throws nprt::Error for another name.
const std::vector<std::string_view>& testSurfaceNames();
TestSurface testSurface(std::string_view name, int level, Sampling sampling, std::uint64_t seed = 7);

/// Mean edge length of the mesh (each undirected edge counted once per triangle side; fine as a scale).
double meanEdgeLength(const Mesh& mesh);

/// The "normal noise" family: every vertex moved along its exact normal by a uniform amount in
/// [-fraction, fraction] x the mean edge length (seeded, SplitMix64). The exact curvature stays
/// that of the smooth surface.
void addNormalNoise(TestSurface& s, double fraction, std::uint64_t seed);

/// How far a curvature estimate is from the truth (CURVATURE.md, "Metrics"):
struct CurvatureError {
  double k1Rms = 0, k2Rms = 0;    ///< RMS of (estimate - truth) / curvatureScale, interior vertices
  double k1RmsBoundary = 0;       ///< the same over boundary vertices (0 on a closed surface)
  double t1Median = 0, t1P95 = 0; ///< T1 angle to the truth modulo 180 degrees, in degrees, ...
  double t1Above10 = 0;           ///< ... and the share above 10 degrees, where |k1 - k2| > 5% of the scale
  std::size_t directionSamples = 0, invalid = 0;
};
CurvatureError curvatureError(const TestSurface& truth, const Curvature& estimate);

} // namespace nprt::surfaces
