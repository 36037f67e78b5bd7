#pragma once
// Principal curvature per vertex, under one convention for every estimator (CURVATURE.md):
// outward normals, convex positive (a sphere of radius r gives k1 = k2 = +1/r), k1 >= k2,
// T1, T2 unit, orthogonal to each other and to the normal, (T1, T2, n) right-handed. Where no
// estimate can be made the vertex is flagged invalid (k1 = k2 = 0, T1, T2 some tangent frame),
// never NaN.

#include "nprt/preprocess/geometry.hpp"
#include "nprt/preprocess/mesh.hpp"
#include "nprt/preprocess/normals.hpp"

#include <cstdint>
#include <string_view>
#include <vector>

namespace nprt::preprocess {

struct Curvature {
  std::vector<float> k1, k2;       ///< #V principal curvatures, k1 >= k2
  std::vector<glm::vec3> t1, t2;   ///< #V principal directions of k1 and k2
  std::vector<glm::vec3> normal;   ///< #V the unit normals the estimate used
  std::vector<std::uint8_t> valid; ///< #V 1 where estimated
};

// Each estimator reads its mesh through a MeshGeometry (geometry.hpp), so that estimators run on
// one mesh share its normals, areas and adjacency; the (positions, triangles) forms build one for
// the call.

/// Taubin 1995, "Estimating the Tensor of Curvature of a Surface from a Polyhedral
/// Approximation", step by step as CURVATURE.md gives it: the matrix
/// M = sum_j w_ij kappa_ij T_ij T_ij^T over the one-ring (w_ij proportional to the area of the
/// triangles on edge ij), restricted to the tangent plane by a Householder reflection, its 2x2
/// minor diagonalised by a Givens rotation (theta = atan2(2 m12, m11 - m22) / 2, no division by
/// m12), k1 = 3 m11' - m22', k2 = 3 m22' - m11'. Parallel over vertices (TBB). A vertex with fewer
/// than two neighbours, or with zero total weight, is invalid.
Curvature taubin1995(MeshGeometry& geometry, NormalWeighting weighting = NormalWeighting::Area);
inline Curvature taubin1995(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                            NormalWeighting weighting = NormalWeighting::Area) {
  MeshGeometry g(positions, triangles);
  return taubin1995(g, weighting);
}

/// Rusinkiewicz 2004 (see curvature_rusinkiewicz.cpp): per-face fit of the second fundamental
/// form to the normal differences, averaged per vertex with mixed Voronoi weights. Sensitive to the
/// normal weighting: Max 1999 normals are much better than area-weighted ones on irregular meshes.
Curvature rusinkiewicz2004(MeshGeometry& geometry, NormalWeighting weighting = NormalWeighting::Max1999);
inline Curvature rusinkiewicz2004(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                                  NormalWeighting weighting = NormalWeighting::Max1999) {
  MeshGeometry g(positions, triangles);
  return rusinkiewicz2004(g, weighting);
}

/// Osculating quadric over the k-ring (see curvature_quadric.cpp); `rings` = k. A vertex whose
/// k-ring has fewer than 5 other vertices is invalid.
Curvature quadricFit(MeshGeometry& geometry, int rings = 2, NormalWeighting weighting = NormalWeighting::Max1999);
inline Curvature quadricFit(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                            int rings = 2, NormalWeighting weighting = NormalWeighting::Max1999) {
  MeshGeometry g(positions, triangles);
  return quadricFit(g, rings, weighting);
}

/// Meyer et al. 2003 (see curvature_meyer.cpp): cotangent mean curvature and angle-deficit
/// Gaussian curvature over mixed Voronoi areas; directions from a fit of the edge curvatures.
Curvature meyer2003(MeshGeometry& geometry, NormalWeighting weighting = NormalWeighting::Max1999);
inline Curvature meyer2003(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                           NormalWeighting weighting = NormalWeighting::Max1999) {
  MeshGeometry g(positions, triangles);
  return meyer2003(g, weighting);
}

/// CGAL's Monge_via_jet_fitting (Cazals & Pouget 2003; Debian's libcgal-dev), the peer the
/// benchmark times ours against: a jet of `degree` (2..4) fitted to the vertex and its
/// `rings`-ring, its Monge form oriented by our vertex normal. A vertex with fewer than
/// (degree + 1)(degree + 2) / 2 points is invalid; throws nprt::Error for a degree outside 2..4.
Curvature cgalJetFitting(MeshGeometry& geometry, int degree = 2, int rings = 2,
                         NormalWeighting weighting = NormalWeighting::Max1999);
inline Curvature cgalJetFitting(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                                int degree = 2, int rings = 2, NormalWeighting weighting = NormalWeighting::Max1999) {
  MeshGeometry g(positions, triangles);
  return cgalJetFitting(g, degree, rings, weighting);
}

/// Cohen-Steiner & Morvan 2003 (see curvature_normal_cycle.cpp): the normal-cycle tensor
/// sum over edges of beta(e) |e n B| e e^T / area(B), B the `rings`-ring disk.
Curvature normalCycle(MeshGeometry& geometry, int rings = 1, NormalWeighting weighting = NormalWeighting::Max1999);
inline Curvature normalCycle(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                             int rings = 1, NormalWeighting weighting = NormalWeighting::Max1999) {
  MeshGeometry g(positions, triangles);
  return normalCycle(g, rings, weighting);
}

/// Parameters of estimateCurvature; each estimator reads those it has.
struct EstimatorOptions {
  NormalWeighting normals = NormalWeighting::Max1999;
  int rings = 2;  ///< quadric, cgal-jet, normal-cycle: the neighbourhood
  int degree = 2; ///< cgal-jet: the jet's degree, 2..4
};

/// The estimator registry: one entry per estimator, read by estimateCurvature, the command line
/// (names, help, defaults), the benches and the tests. Adding an estimator = its file, its
/// function above and one line in estimators() (curvature.cpp).
struct EstimatorInfo {
  std::string_view name;
  Curvature (*estimate)(MeshGeometry& geometry, const EstimatorOptions& options);
  bool usesRings = false;  ///< reads EstimatorOptions::rings
  bool usesDegree = false; ///< reads EstimatorOptions::degree
  NormalWeighting defaultNormals = NormalWeighting::Max1999;
};
/// Every estimator, in a fixed order (the report's first).
const std::vector<EstimatorInfo>& estimators();
/// The entry of that name; throws nprt::Error naming the known ones otherwise.
const EstimatorInfo& estimatorInfo(std::string_view name);

/// The normal weighting an estimator is run with unless told: area for Taubin (the report's
/// choice), Max 1999 for the others (CURVATURE.md: much better on irregular meshes).
NormalWeighting defaultNormalWeighting(std::string_view estimator);

/// The estimator names estimateCurvature knows, in a fixed order.
const std::vector<std::string_view>& estimatorNames();

/// The estimator of that name (one of estimatorNames()); throws nprt::Error otherwise, and for
/// options out of range (rings < 1, degree outside 2..4).
Curvature estimateCurvature(std::string_view estimator, MeshGeometry& geometry, const EstimatorOptions& options);
inline Curvature estimateCurvature(std::string_view estimator, const std::vector<glm::vec3>& positions,
                                   const std::vector<Triangle>& triangles, const EstimatorOptions& options) {
  MeshGeometry g(positions, triangles);
  return estimateCurvature(estimator, g, options);
}

/// An orthonormal tangent frame (t1, t2) with (t1, t2, n) right-handed, for any unit n.
void tangentFrame(const glm::vec3& n, glm::vec3& t1, glm::vec3& t2);

/// The starting point of every estimator: the vertex normals of `weighting`, k1 = k2 = 0, (T1, T2)
/// a tangent frame of each normal, every vertex invalid until an estimate is stored.
Curvature unestimated(MeshGeometry& geometry, NormalWeighting weighting);

/// Stores an estimate for vertex i under the conventions: k1 >= k2 given, T1 = d1 normalised,
/// T2 = n x T1 (right-handed); false (and nothing stored: the vertex stays invalid) when any
/// value is not finite or d1 vanishes.
bool storeEstimate(Curvature& c, std::size_t i, double k1, double k2, const glm::dvec3& d1);
/// The same for an estimator that fits its own normal (quadric, CGAL's jet): that unit normal
/// replaces the vertex normal, with the rest, only when every value is finite.
bool storeEstimate(Curvature& c, std::size_t i, double k1, double k2, const glm::dvec3& d1, const glm::vec3& normal);

} // namespace nprt::preprocess
