// The analytic test surfaces: their exact curvature against independent formulas (CURVATURE.md's
// H and K for the ellipsoid; the Gaussian and mean curvature and Euler's normal curvature of a
// Monge patch), and their meshes: on the surface, manifold, of the right topology, wound outward.

#include "nprt/preprocess/connectivity.hpp"
#include "nprt/surfaces/surfaces.hpp"

#include <catch2/catch.hpp>
#include <glm/glm.hpp>

#include <cmath>
#include <map>

using namespace nprt::preprocess;
using namespace nprt::surfaces;

namespace {
constexpr Sampling kAll[] = {Sampling::Regular, Sampling::Jittered, Sampling::Irregular};

// Every vertex used, no non-manifold edge or vertex, the Euler characteristic and boundary loops
// as expected, and every face wound so its normal agrees with the exact normal at its corners.
void checkMesh(const TestSurface& s, int euler, std::size_t loops) {
  const Connectivity c(s.mesh.positions.size(), s.mesh.triangles);
  INFO(s.name << ": " << s.mesh.positions.size() << " vertices, " << s.mesh.triangles.size() << " triangles");
  CHECK(c.isolatedVertexCount() == 0);
  CHECK(c.nonManifoldEdgeCount() == 0);
  CHECK(c.nonManifoldVertexCount() == 0);
  CHECK(c.componentCount() == 1);
  CHECK(c.boundaryLoopCount() == loops);
  CHECK(static_cast<long>(c.vertexCount()) - static_cast<long>(c.edgeCount()) + static_cast<long>(c.faceCount()) ==
        euler);
  int inverted = 0;
  for (const Triangle& t : s.mesh.triangles) {
    const glm::vec3 n =
        glm::cross(s.mesh.positions[t[1]] - s.mesh.positions[t[0]], s.mesh.positions[t[2]] - s.mesh.positions[t[0]]);
    for (Index v : t) inverted += glm::dot(n, s.normal[v]) <= 0;
  }
  CHECK(inverted == 0);
  std::size_t boundary = 0;
  for (std::size_t v = 0; v < c.vertexCount(); ++v) {
    CHECK(bool(s.boundary[v]) == c.isBoundaryVertex(static_cast<Index>(v)));
    boundary += s.boundary[v];
  }
  CHECK((loops == 0) == (boundary == 0));
}

// k1 >= k2; T1, T2, n orthonormal and right-handed.
void checkFrames(const TestSurface& s) {
  int bad = 0;
  for (std::size_t i = 0; i < s.k1.size(); ++i) {
    const glm::vec3 t1 = s.t1[i], t2 = s.t2[i], n = s.normal[i];
    bad += !(s.k1[i] >= s.k2[i] && std::abs(glm::length(t1) - 1) < 1e-5F && std::abs(glm::length(n) - 1) < 1e-5F &&
             std::abs(glm::dot(t1, n)) < 1e-5F && glm::dot(glm::cross(t1, t2), n) > 0.9999F);
  }
  CHECK(bad == 0);
}
} // namespace

TEST_CASE("Ellipsoid: k1, k2 agree with CURVATURE.md's closed-form H and K, meshes of every family",
          "[preprocess][surfaces]") {
  const double a = 2, b = 1.5, c = 1;
  for (Sampling sampling : kAll) {
    const TestSurface s = ellipsoid(a, b, c, 3, sampling, 5);
    checkMesh(s, 2, 0);
    checkFrames(s);
    double worstK = 0, worstH = 0, worstF = 0;
    for (std::size_t i = 0; i < s.k1.size(); ++i) {
      const glm::dvec3 p(s.mesh.positions[i]);
      worstF = std::max(worstF, std::abs(p.x * p.x / (a * a) + p.y * p.y / (b * b) + p.z * p.z / (c * c) - 1));
      const double h2 = p.x * p.x / std::pow(a, 4) + p.y * p.y / std::pow(b, 4) + p.z * p.z / std::pow(c, 4);
      const double K = 1 / (a * a * b * b * c * c * h2 * h2);
      const double H = (a * a + b * b + c * c - glm::dot(p, p)) / (2 * a * a * b * b * c * c * std::pow(h2, 1.5));
      worstK = std::max(worstK, std::abs(double(s.k1[i]) * s.k2[i] - K) / K);
      worstH = std::max(worstH, std::abs((double(s.k1[i]) + s.k2[i]) / 2 - H) / H);
    }
    INFO(samplingName(sampling) << ": relative K error " << worstK << ", H error " << worstH);
    CHECK(worstF < 1e-6); // float positions
    CHECK(worstK < 1e-5);
    CHECK(worstH < 1e-5);
  }
}

TEST_CASE("Monge patches: K, H and Euler's normal curvature along T1 and T2 from the derivatives",
          "[preprocess][surfaces]") {
  struct Patch {
    TestSurface (*make)(int, Sampling, std::uint64_t);
    double (*f)(double, double);
    // fx, fy, fxx, fxy, fyy
    void (*d)(double, double, double[5]);
  };
  const Patch patches[] = {
      {hyperbolicParaboloid, [](double x, double y) { return (x * x - y * y) / 2; },
       [](double x, double y, double q[5]) { q[0] = x, q[1] = -y, q[2] = 1, q[3] = 0, q[4] = -1; }},
      {monkeySaddle, [](double x, double y) { return x * x * x - 3 * x * y * y; },
       [](double x, double y, double q[5]) {
         q[0] = 3 * x * x - 3 * y * y, q[1] = -6 * x * y, q[2] = 6 * x, q[3] = -6 * y, q[4] = -6 * x;
       }}};
  for (const Patch& patch : patches)
    for (Sampling sampling : kAll) {
      const TestSurface s = patch.make(17, sampling, 3);
      checkMesh(s, 1, 1);
      checkFrames(s);
      double worst = 0;
      for (std::size_t i = 0; i < s.k1.size(); ++i) {
        const glm::dvec3 p(s.mesh.positions[i]);
        CHECK(p.z == Approx(patch.f(p.x, p.y)).margin(1e-6));
        double q[5];
        patch.d(p.x, p.y, q);
        const double W2 = 1 + q[0] * q[0] + q[1] * q[1], W = std::sqrt(W2);
        // With the normal up, convex (bending away from it) positive: the negated textbook forms.
        const double K = (q[2] * q[4] - q[3] * q[3]) / (W2 * W2);
        const double H = -((1 + q[0] * q[0]) * q[4] - 2 * q[0] * q[1] * q[3] + (1 + q[1] * q[1]) * q[2]) / (2 * W2 * W);
        // Euler: the normal curvature along t = a X_x + b X_y (a = t.x, b = t.y) is -II / I.
        auto normalCurvature = [&](const glm::vec3& t) {
          const double A = t.x, B = t.y;
          const double I = (1 + q[0] * q[0]) * A * A + 2 * q[0] * q[1] * A * B + (1 + q[1] * q[1]) * B * B;
          return -(q[2] * A * A + 2 * q[3] * A * B + q[4] * B * B) / W / I;
        };
        worst = std::max({worst, std::abs(double(s.k1[i]) * s.k2[i] - K), std::abs((s.k1[i] + s.k2[i]) / 2.0 - H),
                          std::abs(normalCurvature(s.t1[i]) - s.k1[i]), std::abs(normalCurvature(s.t2[i]) - s.k2[i])});
      }
      INFO(s.name << ", " << samplingName(sampling) << ": worst " << worst);
      CHECK(worst < 2e-5 * s.curvatureScale * s.curvatureScale + 2e-5 * s.curvatureScale);
    }
  // Known values: the saddle's origin is k = +-1 along y and x; the monkey saddle's a flat umbilic.
  const TestSurface h = hyperbolicParaboloid(17, Sampling::Regular, 1);
  const TestSurface m = monkeySaddle(17, Sampling::Regular, 1);
  const std::size_t centre = 8 + 8 * 17;
  CHECK(h.mesh.positions[centre] == glm::vec3(0, 0, 0));
  CHECK(h.k1[centre] == 1.0F);
  CHECK(h.k2[centre] == -1.0F);
  CHECK(std::abs(h.t1[centre].y) == 1.0F);
  CHECK(m.k1[centre] == 0.0F);
  CHECK(m.k2[centre] == 0.0F);
  CHECK(m.umbilic[centre]);
}

TEST_CASE("Sphere, cylinder and torus: every family is a mesh of the right topology on the surface",
          "[preprocess][surfaces]") {
  for (Sampling sampling : kAll) {
    const TestSurface s = sphere(2, 3, sampling, 9);
    checkMesh(s, 2, 0);
    for (std::size_t i = 0; i < s.k1.size(); ++i) CHECK(glm::length(s.mesh.positions[i]) == Approx(2).epsilon(1e-6));
    const TestSurface cy = cylinder(1, 4, 48, 16, sampling, 9);
    checkMesh(cy, 0, 2);
    checkFrames(cy);
    const TestSurface t = torus(3, 1, 48, 16, sampling, 9);
    checkMesh(t, 0, 0);
    checkFrames(t);
    for (std::size_t i = 0; i < t.k1.size(); ++i) { // ((|p_xy| - R)^2 + z^2 = r^2
      const glm::dvec3 p(t.mesh.positions[i]);
      CHECK(std::pow(std::hypot(p.x, p.y) - 3, 2) + p.z * p.z == Approx(1).margin(1e-5));
    }
  }
  // The benchmark's levels halve the edge length.
  for (std::string_view name : testSurfaceNames()) {
    const double e0 = meanEdgeLength(testSurface(name, 0, Sampling::Regular).mesh);
    const double e1 = meanEdgeLength(testSurface(name, 1, Sampling::Regular).mesh);
    INFO(name);
    CHECK(e0 / e1 == Approx(2).epsilon(0.03));
  }
}

TEST_CASE("The benchmark's meshes: every surface, family and level is a valid mesh of its topology",
          "[preprocess][surfaces]") {
  const std::map<std::string_view, std::pair<int, std::size_t>> topology = {{"sphere", {2, 0}},
                                                                            {"ellipsoid", {2, 0}},
                                                                            {"cylinder", {0, 2}},
                                                                            {"torus", {0, 0}},
                                                                            {"hyperbolic-paraboloid", {1, 1}},
                                                                            {"monkey-saddle", {1, 1}}};
  for (std::string_view name : testSurfaceNames())
    for (int level = 0; level < 3; ++level)
      for (Sampling sampling : kAll) {
        const TestSurface s = testSurface(name, level, sampling); // the bench's seed
        INFO(name << ", level " << level << ", " << samplingName(sampling));
        checkMesh(s, topology.at(name).first, topology.at(name).second);
        checkFrames(s);
      }
}
