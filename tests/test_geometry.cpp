// The shared mesh geometry (geometry.hpp): identities its quantities must satisfy, and estimators
// that read one MeshGeometry giving what each gives alone.

#include "nprt/preprocess/curvature.hpp"
#include "nprt/preprocess/geometry.hpp"
#include "nprt/surfaces/surfaces.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <thread>

using namespace nprt::preprocess;
using namespace nprt::surfaces;

namespace {
bool same(const Curvature& a, const Curvature& b) {
  return a.k1 == b.k1 && a.k2 == b.k2 && a.t1 == b.t1 && a.t2 == b.t2 && a.normal == b.normal && a.valid == b.valid;
}
} // namespace

TEST_CASE("Corner quantities: angles sum to pi, mixed areas to the triangle's area", "[preprocess][geometry]") {
  // A jittered torus has acute and obtuse triangles; the obtuse branch of Meyer's rule must also
  // partition the area exactly (A/2 + A/4 + A/4).
  const TestSurface t = torus(3, 1, 24, 8, 0.3, 5);
  MeshGeometry g(t.mesh.positions, t.mesh.triangles);
  const auto& angle = g.cornerAngles();
  const auto& mixed = g.cornerMixedAreas();
  const auto& area = g.faceAreas();
  int obtuse = 0;
  for (std::size_t f = 0; f < g.faceCount(); ++f) {
    CHECK(angle[3 * f] + angle[3 * f + 1] + angle[3 * f + 2] == Approx(std::numbers::pi).epsilon(1e-12));
    CHECK(mixed[3 * f] + mixed[3 * f + 1] + mixed[3 * f + 2] == Approx(area[f]).epsilon(1e-12));
    obtuse += std::max({angle[3 * f], angle[3 * f + 1], angle[3 * f + 2]}) > std::numbers::pi / 2;
    CHECK(glm::length(g.faceNormals()[f]) == Approx(1.0).epsilon(1e-12));
  }
  CHECK(obtuse > 0);
}

TEST_CASE("A right triangle's mixed areas: the Voronoi regions of Meyer et al. 2003", "[preprocess][geometry]") {
  // Legs 2 and 1 at the origin: the circumcentre is the hypotenuse's midpoint (1, 0.5); the
  // right-angle corner's Voronoi region is the rectangle [0, 1] x [0, 0.5], area 1/2 = A / 2.
  const std::vector<glm::vec3> p{{0, 0, 0}, {2, 0, 0}, {0, 1, 0}};
  const std::vector<Triangle> t{{0, 1, 2}};
  MeshGeometry g(p, t);
  CHECK(g.faceAreas()[0] == 1.0);
  CHECK(g.cornerMixedAreas()[0] == Approx(0.5).epsilon(1e-15));
  // Corner 1 (at (2, 0)): the triangle to the leg's midpoint (1, 0) and the circumcentre, 1/4;
  // corner 2 likewise.
  CHECK(g.cornerMixedAreas()[1] == Approx(0.25).epsilon(1e-15));
  CHECK(g.cornerMixedAreas()[2] == Approx(0.25).epsilon(1e-15));
}

TEST_CASE("Estimators on one shared MeshGeometry give what each gives alone", "[preprocess][geometry]") {
  const TestSurface t = torus(3, 1, 32, 12, 0.2, 9);
  MeshGeometry shared(t.mesh.positions, t.mesh.triangles);
  for (const EstimatorInfo& e : estimators()) {
    INFO(e.name);
    const EstimatorOptions o{e.defaultNormals, 2, 2};
    const Curvature alone = estimateCurvature(e.name, t.mesh.positions, t.mesh.triangles, o);
    CHECK(same(estimateCurvature(e.name, shared, o), alone));
  }
}

TEST_CASE("Concurrent first requests build a quantity once, the same for every caller", "[preprocess][geometry]") {
  const TestSurface t = torus(3, 1, 64, 24);
  MeshGeometry g(t.mesh.positions, t.mesh.triangles);
  const std::vector<double>* seen[4] = {};
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k) threads.emplace_back([&, k] { seen[k] = &g.cornerMixedAreas(); });
  for (std::thread& th : threads) th.join();
  for (int k = 1; k < 4; ++k) CHECK(seen[k] == seen[0]);
  MeshGeometry fresh(t.mesh.positions, t.mesh.triangles);
  CHECK(*seen[0] == fresh.cornerMixedAreas());
}
