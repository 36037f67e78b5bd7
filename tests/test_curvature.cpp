// Every estimator against surfaces of known curvature, and the conventions of CURVATURE.md.

#include "nprt/core/error.hpp"
#include "nprt/preprocess/curvature.hpp"
#include "nprt/surfaces/surfaces.hpp"

#include <catch2/catch.hpp>
#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

using namespace nprt::preprocess;
using namespace nprt::surfaces;

namespace {
void checkConventions(const Curvature& c) {
  int bad = 0;
  for (std::size_t i = 0; i < c.k1.size(); ++i) {
    const bool finite = std::isfinite(c.k1[i]) && std::isfinite(c.k2[i]) && std::isfinite(c.t1[i].x) &&
                        std::isfinite(c.t1[i].y) && std::isfinite(c.t1[i].z) && std::isfinite(c.t2[i].x);
    const bool ordered = c.k1[i] >= c.k2[i];
    const bool unit = std::abs(glm::length(c.t1[i]) - 1) < 1e-5F && std::abs(glm::length(c.t2[i]) - 1) < 1e-5F;
    const bool orthogonal = std::abs(glm::dot(c.t1[i], c.t2[i])) < 1e-5F &&
                            std::abs(glm::dot(c.t1[i], c.normal[i])) < 1e-5F &&
                            std::abs(glm::dot(c.t2[i], c.normal[i])) < 1e-5F;
    const bool rightHanded = glm::dot(glm::cross(c.t1[i], c.t2[i]), c.normal[i]) > 0.99F;
    bad += !(finite && ordered && unit && orthogonal && rightHanded);
  }
  CHECK(bad == 0);
}

double angleDeg(glm::vec3 a, glm::vec3 b) { // modulo 180 degrees; atan2 stays accurate for small angles
  const glm::dvec3 x(a), y(b);
  return std::atan2(glm::length(glm::cross(x, y)), std::abs(glm::dot(x, y))) * 180.0 / 3.14159265358979;
}

// Flipping the winding flips the normals: k1, k2 become -k2, -k1, and T1 becomes the old T2
// (checked where k1 - k2 exceeds `directionGap`, if given).
template <class Estimate>
void checkFlippedWinding(TestSurface t, Estimate estimate, std::optional<float> directionGap) {
  const Curvature a = estimate(t.mesh);
  for (Triangle& tr : t.mesh.triangles) std::swap(tr[1], tr[2]);
  const Curvature b = estimate(t.mesh);
  for (std::size_t i = 0; i < a.k1.size(); ++i) {
    CHECK(b.k1[i] == Approx(-a.k2[i]).margin(1e-4));
    CHECK(b.k2[i] == Approx(-a.k1[i]).margin(1e-4));
    if (directionGap && a.k1[i] - a.k2[i] > *directionGap) CHECK(angleDeg(b.t1[i], a.t2[i]) < 0.1);
  }
}
} // namespace

TEST_CASE("Taubin on a sphere: the mean curvature is exact, k1 and k2 within the ring's anisotropy",
          "[preprocess][curvature]") {
  const double r = 2.0;
  const TestSurface s = sphere(r, 3); // 642 vertices
  const Curvature c = taubin1995(s.mesh.positions, s.mesh.triangles, NormalWeighting::Max1999);
  checkConventions(c);
  double worstMean = 0, worstSpread = 0;
  for (std::size_t i = 0; i < c.k1.size(); ++i) {
    CHECK(c.valid[i]);
    worstMean = std::max(worstMean, std::abs((c.k1[i] + c.k2[i]) / 2 * r - 1));
    worstSpread = std::max(worstSpread, static_cast<double>(c.k1[i] - c.k2[i]) * r);
  }
  // With Max 1999 normals (exact on a sphere) every kappa_ij is exactly 1/r, so trace(M) = 1/r and
  // (k1 + k2) / 2 = 2 (m11' + m22') / 2 = 1/r: exact up to float rounding.
  CHECK(worstMean < 1e-5);
  // k1 - k2 = 4 (m11' - m22') comes from the uneven spread of the edge directions around each
  // vertex, which Taubin's factor 3 assumes away: 0.414 / r measured on this icosphere.
  CHECK(worstSpread < 0.45);
}

TEST_CASE("Taubin on a torus: signs, ordering, frames, and the known error", "[preprocess][curvature]") {
  const TestSurface t = torus(3, 1, 96, 32);
  const Curvature c = taubin1995(t.mesh.positions, t.mesh.triangles);
  checkConventions(c);
  double sq = 0, worstAngle = 0;
  int signErrors = 0;
  for (std::size_t i = 0; i < c.k1.size(); ++i) {
    CHECK(c.k1[i] > 0); // the meridian curvature 1/r is the signed maximum everywhere
    // k2 = cos v / (R + r cos v) in [-1/2, 1/4]: its sign where it is beyond Taubin's error (the
    // inner, saddle-shaped side, k2 < -0.3).
    if (std::abs(t.k2[i]) > 0.3F) signErrors += (c.k2[i] > 0) != (t.k2[i] > 0);
    sq += std::pow(c.k1[i] - t.k1[i], 2);
    worstAngle = std::max(worstAngle, angleDeg(c.t1[i], t.t1[i]));
  }
  CHECK(signErrors == 0);
  const double rms = std::sqrt(sq / static_cast<double>(c.k1.size())) / t.curvatureScale;
  // CURVATURE.md: Taubin does not converge on tori, 25-32% RMS k1 error. Measured here 31.5%.
  CHECK(rms > 0.2);
  CHECK(rms < 0.35);
  CHECK(worstAngle < 22.0); // 19.8 degrees measured
}

TEST_CASE("Taubin on an open cylinder: boundary vertices estimated, no NaN", "[preprocess][curvature]") {
  const TestSurface cy = cylinder(1, 4, 48, 24);
  const Curvature c = taubin1995(cy.mesh.positions, cy.mesh.triangles);
  checkConventions(c);
  double worstK1 = 0, worstK2 = 0, worstAngle = 0;
  for (std::size_t i = 0; i < c.k1.size(); ++i) {
    CHECK(c.valid[i]);
    if (cy.boundary[i]) continue;
    worstK1 = std::max(worstK1, static_cast<double>(std::abs(c.k1[i] - cy.k1[i])));
    worstK2 = std::max(worstK2, static_cast<double>(std::abs(c.k2[i] - cy.k2[i])));
    worstAngle = std::max(worstAngle, angleDeg(c.t1[i], cy.t1[i]));
  }
  // Measured: 0.114, 0.194 (times 1/r) and 11.1 degrees; regression guards with a margin.
  CHECK(worstK1 < 0.13);
  CHECK(worstK2 < 0.21);
  CHECK(worstAngle < 12.5);
}

TEST_CASE("Taubin: flipping the winding negates and swaps k1 and k2", "[preprocess][curvature]") {
  checkFlippedWinding(
      torus(3, 1, 48, 16), [](const Mesh& m) { return taubin1995(m.positions, m.triangles); },
      -std::numeric_limits<float>::infinity());
}

TEST_CASE("Taubin: valence-3 vertices, isolated vertices and degenerate faces", "[preprocess][curvature]") {
  // A tetrahedron (valence 3 everywhere), an unused vertex, and a zero-area triangle.
  const std::vector<glm::vec3> p{{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}, {5, 5, 5}, {2, 2, 2}};
  const std::vector<Triangle> t{{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}, {0, 5, 0}};
  const Curvature c = taubin1995(p, t);
  checkConventions(c);
  for (int i = 0; i < 4; ++i) {
    CHECK(c.valid[i]);
    CHECK(c.k1[i] > 0); // convex
  }
  CHECK_FALSE(c.valid[4]);
  CHECK(c.k1[4] == 0.0F);
}

namespace {
struct Errors {
  double k1Rms, t1Median, t1P95;
};
// k1 RMS over interior vertices / the surface's scale; T1 angle (mod 180) where |k1 - k2| > 5% of it.
Errors errors(const TestSurface& t, const Curvature& c) {
  double sq = 0;
  int n = 0;
  std::vector<double> ang;
  for (std::size_t i = 0; i < c.k1.size(); ++i) {
    if (t.boundary[i]) continue;
    sq += std::pow(c.k1[i] - t.k1[i], 2), ++n;
    if (!t.umbilic[i] && std::abs(t.k1[i] - t.k2[i]) > 0.05F * t.curvatureScale)
      ang.push_back(angleDeg(c.t1[i], t.t1[i]));
  }
  std::sort(ang.begin(), ang.end());
  return {std::sqrt(sq / n) / t.curvatureScale, ang.empty() ? 0 : ang[ang.size() / 2],
          ang.empty() ? 0 : ang[ang.size() * 95 / 100]};
}
} // namespace

TEST_CASE("Rusinkiewicz 2004: exact on spheres and cylinders, second order on a regular torus",
          "[preprocess][curvature]") {
  const TestSurface s = sphere(2.0, 3);
  const Curvature cs = rusinkiewicz2004(s.mesh.positions, s.mesh.triangles);
  checkConventions(cs);
  for (std::size_t i = 0; i < cs.k1.size(); ++i) {
    // Max 1999 normals are exact on a sphere, so every normal difference is exactly dp / r.
    CHECK(cs.k1[i] * 2 == Approx(1.0).epsilon(1e-5));
    CHECK(cs.k2[i] * 2 == Approx(1.0).epsilon(1e-5));
  }
  const TestSurface cy = cylinder(1, 4, 48, 24);
  const Curvature cc = rusinkiewicz2004(cy.mesh.positions, cy.mesh.triangles);
  checkConventions(cc);
  CHECK(errors(cy, cc).k1Rms < 1e-4);
  // Halving the edge length: the error falls about 4x (measured 4.0x and 3.5x).
  double previous = 1;
  for (int res : {48, 96, 192}) {
    const TestSurface t = torus(3, 1, res, res / 3);
    const double e = errors(t, rusinkiewicz2004(t.mesh.positions, t.mesh.triangles)).k1Rms;
    INFO(res << " x " << res / 3 << ": k1 RMS " << e);
    if (res > 48) CHECK(previous / e > 3.3);
    previous = e;
  }
}

TEST_CASE("Curvature on a tangentially jittered torus: the figures of CURVATURE.md", "[preprocess][curvature]") {
  const TestSurface t = torus(3, 1, 192, 64, 0.3, 7); // jitter up to 0.3 of the grid step
  const Errors r = errors(t, rusinkiewicz2004(t.mesh.positions, t.mesh.triangles, NormalWeighting::Max1999));
  const Errors ra = errors(t, rusinkiewicz2004(t.mesh.positions, t.mesh.triangles, NormalWeighting::Area));
  const Errors ta = errors(t, taubin1995(t.mesh.positions, t.mesh.triangles));
  // CURVATURE.md: 0.023 / 0.56 / 1.6 (Max 1999), 0.111 / 2.4 / 6.3 (area), 0.257 / 12.6 / 31.9
  // (Taubin). Measured here: 0.0225 / 0.55 / 1.60, 0.110 / 2.34 / 6.28, 0.255 / 12.4 / 31.7.
  CHECK(r.k1Rms < 0.025);
  CHECK(r.t1Median < 0.6);
  CHECK(r.t1P95 < 1.8);
  CHECK(ra.k1Rms < 0.12);
  CHECK(ra.t1Median > r.t1Median); // area-weighted normals are worse on irregular meshes
  CHECK(ta.k1Rms > 0.2);           // Taubin does not converge
}

TEST_CASE("Rusinkiewicz 2004: flipped winding, valence 3, boundaries, no NaN", "[preprocess][curvature]") {
  checkFlippedWinding(
      torus(3, 1, 48, 16, 0.2, 3), [](const Mesh& m) { return rusinkiewicz2004(m.positions, m.triangles); }, 0.05F);
  const std::vector<glm::vec3> p{{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}, {5, 5, 5}, {2, 2, 2}};
  const std::vector<Triangle> tri{{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}, {0, 5, 0}};
  const Curvature c = rusinkiewicz2004(p, tri);
  checkConventions(c);
  for (int i = 0; i < 4; ++i) CHECK((c.valid[i] && c.k2[i] > 0)); // a tetrahedron is convex
  CHECK_FALSE(c.valid[4]);
  const TestSurface cy = cylinder(1, 4, 48, 24);
  checkConventions(rusinkiewicz2004(cy.mesh.positions, cy.mesh.triangles));
  CHECK_THROWS_AS(estimateCurvature("nonsense", p, tri, {NormalWeighting::Area}), nprt::Error);
}

TEST_CASE("Quadric fit (2-ring): the issue's targets on a 12k-vertex jittered torus, 4x convergence",
          "[preprocess][curvature]") {
  const TestSurface t = torus(3, 1, 192, 64, 0.3, 7); // 12,288 vertices
  const Curvature c = quadricFit(t.mesh.positions, t.mesh.triangles, 2);
  checkConventions(c);
  const Errors e = errors(t, c);
  INFO("k1 RMS " << e.k1Rms << ", T1 median " << e.t1Median << ", p95 " << e.t1P95);
  // Issue 6's targets for the best estimator: k1 <= 1%, T1 median <= 0.5, p95 <= 2 degrees.
  // Measured: 0.0097, 0.29, 0.77 (CURVATURE.md's scratch quadric: 0.009, 0.93, 2.1).
  CHECK(e.k1Rms <= 0.01);
  CHECK(e.t1Median <= 0.5);
  CHECK(e.t1P95 <= 2.0);
  double previous = 1;
  for (int res : {48, 96, 192}) { // measured 4.2x and 4.1x
    const TestSurface r = torus(3, 1, res, res / 3);
    const double k = errors(r, quadricFit(r.mesh.positions, r.mesh.triangles, 2)).k1Rms;
    if (res > 48) CHECK(previous / k > 3.5);
    previous = k;
  }
}

TEST_CASE("Quadric fit: sphere, flipped winding, low valence, no NaN", "[preprocess][curvature]") {
  const TestSurface s = sphere(2.0, 3);
  const Curvature c = quadricFit(s.mesh.positions, s.mesh.triangles, 2);
  checkConventions(c);
  for (std::size_t i = 0; i < c.k1.size(); ++i) {
    CHECK(c.k1[i] * 2 == Approx(1.0).margin(0.03)); // measured 2.3% at worst at this resolution
    CHECK(c.k2[i] * 2 == Approx(1.0).margin(0.03));
  }
  const TestSurface cy = cylinder(1, 4, 48, 24);
  const Curvature cc = quadricFit(cy.mesh.positions, cy.mesh.triangles, 2);
  checkConventions(cc);
  const Errors ec = errors(cy, cc);
  CHECK(ec.k1Rms < 0.018); // measured 0.0163: a paraboloid, not a circle, over the 2-ring
  CHECK(ec.t1P95 < 0.1);
  checkFlippedWinding(
      torus(3, 1, 48, 16, 0.2, 3), [](const Mesh& m) { return quadricFit(m.positions, m.triangles, 2); }, std::nullopt);
  // A tetrahedron: its 2-ring is still the 3 other vertices, fewer than the 5 a fit needs.
  const std::vector<glm::vec3> p{{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  const std::vector<Triangle> tri{{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  const Curvature q = quadricFit(p, tri, 2);
  checkConventions(q);
  for (int i = 0; i < 4; ++i) CHECK_FALSE(q.valid[i]); // flagged, not NaN
}

TEST_CASE("Meyer 2003: exact on spheres, converges on a regular torus, not on a jittered one",
          "[preprocess][curvature]") {
  const TestSurface s = sphere(2.0, 3);
  const Curvature cs = meyer2003(s.mesh.positions, s.mesh.triangles);
  checkConventions(cs);
  for (std::size_t i = 0; i < cs.k1.size(); ++i) CHECK(cs.k1[i] * 2 == Approx(1.0).margin(1e-4)); // measured 3.7e-6
  const TestSurface cy = cylinder(1, 4, 48, 24);
  const Curvature cc = meyer2003(cy.mesh.positions, cy.mesh.triangles);
  checkConventions(cc); // boundary vertices included (angle deficit against pi)
  CHECK(errors(cy, cc).k1Rms < 1e-4);
  double previous = 1;
  for (int res : {48, 96, 192}) { // measured 3.6x and 4.0x
    const TestSurface t = torus(3, 1, res, res / 3);
    const double e = errors(t, meyer2003(t.mesh.positions, t.mesh.triangles)).k1Rms;
    if (res > 48) CHECK(previous / e > 3.3);
    previous = e;
  }
  const TestSurface j = torus(3, 1, 192, 64, 0.3, 7);
  const Errors ej = errors(j, meyer2003(j.mesh.positions, j.mesh.triangles));
  CHECK(ej.k1Rms > 0.1);  // CURVATURE.md: 0.199 for (H, K); measured 0.153 here
  CHECK(ej.k1Rms < 0.17); // a regression guard
  checkFlippedWinding(
      torus(3, 1, 48, 16, 0.2, 3), [](const Mesh& m) { return meyer2003(m.positions, m.triangles); }, std::nullopt);
}

namespace {
// What every estimator must survive: a tetrahedron (valence 3), an unused vertex and a zero-area
// triangle, and an open cylinder's boundary: the conventions hold, nothing is NaN, the unused
// vertex is flagged.
template <class Estimate> void checkRobustness(Estimate estimate) {
  const std::vector<glm::vec3> p{{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}, {5, 5, 5}, {2, 2, 2}};
  const std::vector<Triangle> tri{{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}, {0, 5, 0}};
  Mesh m;
  m.positions = p, m.triangles = tri;
  const Curvature c = estimate(m);
  checkConventions(c);
  CHECK_FALSE(c.valid[4]);
  const TestSurface cy = cylinder(1, 4, 48, 24);
  const Curvature cc = estimate(cy.mesh);
  checkConventions(cc);
  int boundaryValid = 0;
  for (std::size_t i = 0; i < cc.k1.size(); ++i) boundaryValid += cy.boundary[i] && cc.valid[i];
  CHECK(boundaryValid == 2 * 48); // the rims are estimated too
}
} // namespace

TEST_CASE("CGAL jet fitting: our conventions on CGAL's Monge form, CURVATURE.md's figures", "[preprocess][curvature]") {
  auto jet = [](int degree, int rings) {
    return [=](const Mesh& m) { return cgalJetFitting(m.positions, m.triangles, degree, rings); };
  };
  const TestSurface s = sphere(2.0, 3);
  const Curvature cs = jet(2, 2)(s.mesh);
  checkConventions(cs);
  double worst = 0;
  for (std::size_t i = 0; i < cs.k1.size(); ++i) {
    CHECK(cs.valid[i]);
    worst = std::max({worst, std::abs(cs.k1[i] * 2.0 - 1), std::abs(cs.k2[i] * 2.0 - 1)});
  }
  CHECK(worst < 0.032); // convex positive (CGAL's own sign is the opposite); measured 2.9% at worst
  const TestSurface cy = cylinder(1, 4, 48, 24);
  CHECK(errors(cy, jet(2, 2)(cy.mesh)).k1Rms < 0.022); // measured 0.019
  // CURVATURE.md on the 12k jittered torus: d = 2 2-ring 0.011 / 0.18 / 0.64, d = 4 3-ring
  // 0.0006 / 0.01 / 0.04. Measured here: 0.0114 / 0.186 / 0.631 and 0.00065 / 0.015 / 0.040.
  const TestSurface t = torus(3, 1, 192, 64, 0.3, 7);
  const Errors e2 = errors(t, jet(2, 2)(t.mesh)), e4 = errors(t, jet(4, 3)(t.mesh));
  INFO("d2: " << e2.k1Rms << " " << e2.t1Median << " " << e2.t1P95 << "; d4: " << e4.k1Rms << " " << e4.t1Median << " "
              << e4.t1P95);
  CHECK(e2.k1Rms < 0.0125);
  CHECK(e2.t1Median < 0.21);
  CHECK(e2.t1P95 < 0.7);
  CHECK(e4.k1Rms < 0.0008);
  CHECK(e4.t1Median < 0.02);
  CHECK(e4.t1P95 < 0.05);
  checkFlippedWinding(torus(3, 1, 48, 16, 0.2, 3), jet(2, 2), 0.05F);
  checkRobustness(jet(2, 2));
  checkRobustness(jet(4, 3));
  CHECK_THROWS_AS(cgalJetFitting(s.mesh.positions, s.mesh.triangles, 5, 3), nprt::Error);
}

TEST_CASE("Normal cycle (Cohen-Steiner & Morvan 2003): cylinder, sphere, second order on a regular torus",
          "[preprocess][curvature]") {
  auto nc = [](int rings) { return [=](const Mesh& m) { return normalCycle(m.positions, m.triangles, rings); }; };
  const TestSurface cy = cylinder(1, 4, 48, 24);
  const Curvature cc = nc(1)(cy.mesh);
  checkConventions(cc);
  // Only the edges along the axis are bent, each by 2 pi / 48: the tensor is 1/r across them up
  // to the disk's area (the triangles are not Voronoi regions); measured 7.1e-4.
  const Errors ec = errors(cy, cc);
  CHECK(ec.k1Rms < 1e-3);
  CHECK(ec.t1P95 < 0.05);
  const TestSurface s = sphere(2.0, 3);
  const Curvature cs = nc(1)(s.mesh);
  for (std::size_t i = 0; i < cs.k1.size(); ++i) {
    CHECK(cs.k1[i] * 2 == Approx(1).margin(0.04)); // measured 0.964 .. 1.038
    CHECK(cs.k2[i] * 2 == Approx(1).margin(0.04));
  }
  double previous = 1; // measured 0.0038, 0.00097, 0.00024: 3.9x and 4.0x
  for (int res : {48, 96, 192}) {
    const TestSurface t = torus(3, 1, res, res / 3);
    const double e = errors(t, nc(1)(t.mesh)).k1Rms;
    if (res > 48) CHECK(previous / e > 3.5);
    previous = e;
  }
  // It does not converge on a jittered torus: measured 0.075 / 1.67 / 5.3 (1-ring).
  const TestSurface j = torus(3, 1, 192, 64, 0.3, 7);
  const Errors ej = errors(j, nc(1)(j.mesh));
  CHECK(ej.k1Rms > 0.05);
  CHECK(ej.k1Rms < 0.085);
  CHECK(ej.t1Median < 1.9);
  checkFlippedWinding(torus(3, 1, 48, 16, 0.2, 3), nc(1), 0.05F);
  checkFlippedWinding(torus(3, 1, 48, 16, 0.2, 3), nc(2), 0.05F);
  checkRobustness(nc(1));
  checkRobustness(nc(3));
}

TEST_CASE("Every estimator by name: the registry, its options, the same conventions", "[preprocess][curvature]") {
  const TestSurface t = torus(3, 1, 48, 16, 0.2, 3);
  // Skinny triangles (aspect 20:1 on a cylinder of 64 x 2 quads): users of other libraries report
  // sign flips on convex regions and swapped k1 / k2 there.
  const TestSurface skinny = cylinder(1, 4, 64, 2);
  for (std::string_view name : estimatorNames()) {
    INFO(name);
    const Curvature c = estimateCurvature(name, t.mesh.positions, t.mesh.triangles, {});
    checkConventions(c);
    for (std::size_t i = 0; i < c.k1.size(); ++i) CHECK(c.k1[i] > 0); // 1/r everywhere
    checkRobustness([&](const Mesh& m) { return estimateCurvature(name, m.positions, m.triangles, {}); });
    const Curvature k = estimateCurvature(name, skinny.mesh.positions, skinny.mesh.triangles, {});
    checkConventions(k);
    int wrong = 0;
    for (std::size_t i = 0; i < k.k1.size(); ++i)
      if (!skinny.boundary[i]) wrong += !(k.k1[i] > 0.5F && angleDeg(k.t1[i], skinny.t1[i]) < 10);
    CHECK(wrong == 0);
  }
  CHECK_THROWS_AS(estimateCurvature("quadric", t.mesh.positions, t.mesh.triangles, {NormalWeighting::Area, 0}),
                  nprt::Error);
  CHECK_THROWS_AS(estimateCurvature("cgal-jet", t.mesh.positions, t.mesh.triangles, {NormalWeighting::Area, 2, 1}),
                  nprt::Error);
}
