#pragma once
// Analytic test surfaces with their exact curvature per vertex (CURVATURE.md, "Ground truth"):
// outward normals, convex positive, k1 >= k2, T1 / T2 the directions of k1 / k2.

#include "nprt/preprocess/mesh.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace nprt::preprocess {

struct TestSurface {
  std::string name;
  Mesh mesh;
  std::vector<float> k1, k2;          ///< exact principal curvatures
  std::vector<glm::vec3> t1, t2;      ///< exact principal directions (undefined where umbilic)
  std::vector<glm::vec3> normal;      ///< exact outward unit normal
  std::vector<std::uint8_t> umbilic;  ///< 1 where k1 = k2 (directions undefined)
  std::vector<std::uint8_t> boundary; ///< 1 on the boundary of an open surface
  float curvatureScale = 1.0F;        ///< the scale errors are divided by (1/r for a sphere, a torus, a cylinder)
};

/// Sphere of radius r: an icosahedron subdivided `levels` times (each halving the edge), projected.
TestSurface sphere(double r, int levels);
/// Open cylinder of radius r and height h: `around` x (`along` + 1) vertices.
TestSurface cylinder(double r, double h, int around, int along);
/// Torus ((R + r cos v) cos u, (R + r cos v) sin u, r sin v): nu x nv vertices. `jitter` > 0 moves
/// every vertex on the surface by up to jitter grid steps in u and v (seeded, SplitMix64), the
/// "tangentially jittered" family of CURVATURE.md; the exact curvature is that of the moved point.
TestSurface torus(double R, double r, int nu, int nv, double jitter = 0.0, std::uint64_t seed = 1);

/// Mean edge length of the mesh (each undirected edge counted once per triangle side; fine as a scale).
double meanEdgeLength(const Mesh& mesh);

/// The "normal noise" family: every vertex moved along its exact normal by a uniform amount in
/// [-fraction, fraction] x the mean edge length (seeded, SplitMix64). The exact curvature stays
/// that of the smooth surface.
void addNormalNoise(TestSurface& s, double fraction, std::uint64_t seed);

} // namespace nprt::preprocess
