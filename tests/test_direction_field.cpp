// The pencil style's stroke field: the global smoothest aligned line field (direction_field.hpp)
// against surfaces whose principal directions are known exactly, and the singular-face count.

#include "nprt/core/random.hpp"
#include "nprt/preprocess/direction_field.hpp"
#include "nprt/surfaces/surfaces.hpp"

#include <catch2/catch.hpp>

#include <glm/glm.hpp>

#include <cmath>

using namespace nprt;

namespace {
preprocess::Curvature exactCurvature(const surfaces::TestSurface& s) {
  preprocess::Curvature c;
  c.k1 = s.k1, c.k2 = s.k2, c.t1 = s.t1, c.t2 = s.t2, c.normal = s.normal;
  c.valid.assign(s.k1.size(), 1);
  return c;
}
} // namespace

TEST_CASE("Global direction field: a torus keeps its exact principal directions and no singular face",
          "[preprocess][directions]") {
  // No umbilic point on a torus (k1 - k2 >= 0.75 here): the aligned field is the exact one, and a
  // line field on a surface of Euler characteristic 0 needs no singularity.
  const surfaces::TestSurface torus = surfaces::torus(3.0, 1.0, 96, 32);
  preprocess::Curvature c = exactCurvature(torus);
  CHECK(preprocess::singularFaces(torus.mesh.positions, torus.mesh.triangles, c.t1) == 0);
  preprocess::globalPrincipalDirections(torus.mesh.positions, torus.mesh.triangles, c);
  double worst = 0;
  for (std::size_t v = 0; v < c.t1.size(); ++v)
    worst = std::max(worst, std::acos(std::min(1.0, std::abs(static_cast<double>(glm::dot(c.t1[v], torus.t1[v]))))));
  INFO("largest angle to the exact T1: " << glm::degrees(worst) << " degrees");
  CHECK(glm::degrees(worst) < 2.0);
  CHECK(preprocess::singularFaces(torus.mesh.positions, torus.mesh.triangles, c.t1) == 0);
  for (std::size_t v = 0; v < c.t1.size(); ++v) CHECK(std::abs(glm::dot(c.t2[v], c.t1[v])) < 1e-5F);
}

TEST_CASE("Global direction field: random directions on a sphere become a field with a few singularities",
          "[preprocess][directions]") {
  // Umbilic everywhere: no data term, the smoothest field of the connection Laplacian. By
  // Poincare-Hopf its indices add up to 2 (half-integers for a line field): at least 2 singular
  // faces; random directions have a quarter of the faces singular, the smooth field a handful
  // (6-8 by the solvers tried: at most 2% of the random field's asked).
  const surfaces::TestSurface sphere = surfaces::sphere(1.0, 4);
  preprocess::Curvature c = exactCurvature(sphere);
  SplitMix64 rng{5};
  for (std::size_t v = 0; v < c.t1.size(); ++v) {
    const glm::vec3 n = c.normal[v];
    const glm::vec3 a = glm::normalize(glm::cross(n, std::abs(n.x) < 0.9F ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0)));
    const glm::vec3 b = glm::cross(n, a);
    const float t = static_cast<float>(2 * M_PI * rng.uniform());
    c.t1[v] = std::cos(t) * a + std::sin(t) * b, c.k2[v] = c.k1[v];
  }
  const std::size_t before = preprocess::singularFaces(sphere.mesh.positions, sphere.mesh.triangles, c.t1);
  preprocess::globalPrincipalDirections(sphere.mesh.positions, sphere.mesh.triangles, c);
  const std::size_t after = preprocess::singularFaces(sphere.mesh.positions, sphere.mesh.triangles, c.t1);
  INFO(sphere.mesh.triangles.size() << " faces: " << before << " singular before, " << after << " after");
  CHECK(before > 500);
  CHECK(after >= 2);
  CHECK(after * 50 <= before);
}

TEST_CASE("Singular faces: a vortex and a half vortex are found, a constant field has none",
          "[preprocess][directions]") {
  // One triangle around the origin in the plane z = 0: the field tangent to circles (index 1)
  // turns once around it, a constant field not at all, the line field at half the polar angle
  // (index 1/2) half a turn.
  std::vector<glm::vec3> q{{1, 0, 0}, {-0.5F, 0.866F, 0}, {-0.5F, -0.866F, 0}};
  const std::vector<preprocess::Triangle> one{{0, 1, 2}};
  std::vector<glm::vec3> circles, constant(3, glm::vec3(1, 0, 0));
  for (const glm::vec3& x : q) circles.push_back(glm::normalize(glm::vec3(-x.y, x.x, 0)));
  CHECK(preprocess::singularFaces(q, one, circles) == 1);
  CHECK(preprocess::singularFaces(q, one, constant) == 0);
  std::vector<glm::vec3> half;
  for (const glm::vec3& x : q) {
    const float a = 0.5F * std::atan2(x.y, x.x);
    half.emplace_back(std::cos(a), std::sin(a), 0);
  }
  CHECK(preprocess::singularFaces(q, one, half) == 1);
}
