// Vertex normals: outward on a closed convex mesh, exact where theory says so, never NaN.

#include "nprt/preprocess/normals.hpp"

#include <catch2/catch.hpp>
#include <glm/geometric.hpp>

#include <cmath>

using namespace nprt::preprocess;

namespace {
// An octahedron with one vertex pushed out: faces of different sizes around the apex.
struct Octa {
  std::vector<glm::vec3> p{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<Triangle> t{{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
};
} // namespace

TEST_CASE("Normals of a regular octahedron point along the vertex directions", "[preprocess][normals]") {
  const Octa o;
  for (NormalWeighting w : {NormalWeighting::Area, NormalWeighting::Angle, NormalWeighting::Max1999}) {
    const auto n = vertexNormals(o.p, o.t, w);
    for (std::size_t v = 0; v < o.p.size(); ++v) CHECK(glm::dot(n[v], o.p[v]) == Approx(1.0).epsilon(1e-6));
  }
}

TEST_CASE("Max 1999 weights are exact for points of a sphere", "[preprocess][normals]") {
  // Max (1999) proves the weights give the exact normal when the one-ring lies on a sphere through
  // the vertex. An irregular ring on the unit sphere around the north pole:
  std::vector<glm::vec3> p{{0, 0, 1}};
  const double angles[] = {0.0, 1.1, 1.9, 3.3, 4.0, 5.2};
  const double polar[] = {0.3, 0.5, 0.2, 0.45, 0.35, 0.25};
  for (int k = 0; k < 6; ++k)
    p.emplace_back(std::sin(polar[k]) * std::cos(angles[k]), std::sin(polar[k]) * std::sin(angles[k]),
                   std::cos(polar[k]));
  std::vector<Triangle> t;
  for (Index k = 0; k < 6; ++k) t.push_back({0, 1 + k, 1 + (k + 1) % 6});
  const auto maxN = vertexNormals(p, t, NormalWeighting::Max1999);
  const auto areaN = vertexNormals(p, t, NormalWeighting::Area);
  const double maxErr = std::acos(std::min(1.0, static_cast<double>(maxN[0].z)));
  const double areaErr = std::acos(std::min(1.0, static_cast<double>(areaN[0].z)));
  CHECK(maxErr < 1e-3);         // float rounding only
  CHECK(areaErr > 10 * maxErr); // area weighting is biased by the uneven ring
}

TEST_CASE("Degenerate corners and unused vertices never give NaN", "[preprocess][normals]") {
  std::vector<glm::vec3> p{{0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {5, 5, 5}};
  std::vector<Triangle> t{{0, 1, 2}};
  for (NormalWeighting w : {NormalWeighting::Area, NormalWeighting::Angle, NormalWeighting::Max1999}) {
    for (const glm::vec3& n : vertexNormals(p, t, w)) {
      CHECK(std::isfinite(n.x));
      CHECK(glm::length(n) == Approx(1.0));
    }
  }
}
