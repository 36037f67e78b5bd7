// Hatch coordinates (the report's eq. 1-4) on a flat patch with a known T1, and feature edges.

#include "nprt/preprocess/feature_edges.hpp"
#include "nprt/preprocess/hatch_coordinates.hpp"
#include "nprt/preprocess/mesh_info.hpp"
#include "nprt/preprocess/mesh_io.hpp"
#include "nprt/surfaces/surfaces.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>
#include <glm/glm.hpp>

using namespace nprt::preprocess;
using namespace nprt::surfaces;

TEST_CASE("Hatch coordinates on a flat patch are the projections onto T1 and T2", "[preprocess][hatch]") {
  // A tilted plane patch; all normals n, all T1 at angle a in the plane.
  const glm::vec3 n = glm::normalize(glm::vec3(0.2F, -0.3F, 1.0F));
  const glm::vec3 u = glm::normalize(glm::cross(n, glm::vec3(1, 0, 0))), w = glm::cross(n, u);
  const float a = 0.7F;
  const glm::vec3 t1 = std::cos(a) * u + std::sin(a) * w, t2 = glm::cross(n, t1);
  std::vector<glm::vec3> p;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) p.push_back(0.3F * float(i) * u + 0.25F * float(j) * w + 0.1F * float(i * j) * u);
  std::vector<Triangle> tris{{0, 1, 5}, {0, 5, 4}, {6, 7, 11}, {10, 14, 15}};
  const std::vector<glm::vec3> normals(p.size(), n), T1(p.size(), t1), T2(p.size(), t2);
  const float scale = 2.5F;
  const auto h = hatchCoordinates(p, tris, normals, T1, T2, scale);
  for (std::size_t f = 0; f < tris.size(); ++f)
    for (int s = 0; s < 3; ++s)
      for (int c = 0; c < 3; ++c) {
        const glm::vec3 d = p[tris[f][c]] - p[tris[f][s]];
        const glm::vec2 got = h[f][3 * c + s];
        CHECK(got.x == Approx(scale * glm::dot(d, t1)).margin(1e-5));
        CHECK(got.y == Approx(scale * glm::dot(d, t2)).margin(1e-5));
        if (c == s) CHECK(got == glm::vec2(0.0F)); // (s, t) = (0, 0) at the source vertex
      }
  // Off the plane, only the tangential part counts: lifting a vertex along n changes nothing.
  p[5] += 0.4F * n;
  const auto lifted = hatchCoordinates(p, tris, normals, T1, T2, scale);
  CHECK(lifted[0][3 * 2 + 0].x == Approx(h[0][3 * 2 + 0].x).margin(1e-5));
}

TEST_CASE("Feature edges: the cube's 12 creases, boundaries as nprt info counts them", "[preprocess][features]") {
  const Mesh cube = readMesh(nprt::test::sharedMeshes() / "cube_quad.off");
  const FeatureEdges e = featureEdges(cube.positions, cube.triangles);
  CHECK(e.vertices.size() == 18);
  int creases = 0;
  for (auto c : e.crease) creases += c;
  CHECK(creases == 12); // the diagonals of the faces are flat
  const Mesh open = readMesh(nprt::test::sharedMeshes() / "mesh_with_border.off");
  const FeatureEdges b = featureEdges(open.positions, open.triangles);
  std::size_t boundary = 0;
  for (auto x : b.boundary) boundary += x;
  CHECK(boundary == meshInfo(open).boundaryEdges);
}

TEST_CASE("Silhouette edges of a sphere lie where the normal is orthogonal to the view", "[preprocess][features]") {
  const TestSurface s = sphere(1.0, 3);
  const glm::vec3 eye(0, 0, 10);
  const FeatureEdges e = featureEdges(s.mesh.positions, s.mesh.triangles);
  const auto sil = silhouetteEdges(e, s.mesh.positions, s.mesh.triangles, eye);
  int count = 0;
  for (std::size_t i = 0; i < sil.size(); ++i) {
    if (!sil[i]) continue;
    ++count;
    const glm::vec3 m = 0.5F * (s.mesh.positions[e.vertices[i][0]] + s.mesh.positions[e.vertices[i][1]]);
    // The contour generator from a point at distance 10 lies at n . (eye - p) = 0, z = 0.1; edges
    // of this icosphere are 0.06 long.
    CHECK(std::abs(glm::dot(glm::normalize(m), glm::normalize(eye - m))) < 0.08);
  }
  CHECK(count >= 40); // a closed loop around the sphere, ~2 pi / 0.06 edges
  // An orthographic view along z: the contour generator is the equator z = 0 exactly.
  const auto ortho = silhouetteEdges(e, s.mesh.positions, s.mesh.triangles, Viewpoint::towards({0, 0, 1}));
  int orthoCount = 0;
  for (std::size_t i = 0; i < ortho.size(); ++i) {
    if (!ortho[i]) continue;
    ++orthoCount;
    const glm::vec3 m = 0.5F * (s.mesh.positions[e.vertices[i][0]] + s.mesh.positions[e.vertices[i][1]]);
    CHECK(std::abs(glm::normalize(m).z) < 0.08);
  }
  CHECK(orthoCount >= 40);
}

namespace {
/// How far apart two coordinate sets are, in tiles, modulo whole tiles (the texture repeats):
/// along the strokes (s) and across them (t), where a mismatch shows.
glm::vec2 apart(glm::vec2 a, glm::vec2 b) {
  const glm::vec2 d = a - b;
  return glm::abs(d - glm::round(d));
}
/// The largest difference in s and in t between two of a face's sets at the same corner.
glm::vec2 setMismatch(const std::vector<FaceHatch>& h) {
  glm::vec2 worst(0.0F);
  for (const FaceHatch& f : h)
    for (int c = 0; c < 3; ++c)
      for (int s = 1; s < 3; ++s) worst = glm::max(worst, apart(f[3 * c + s], f[3 * c]));
  return worst;
}
} // namespace

namespace {
/// Per face: whether its three sets are one chart (the same values at every corner).
bool oneChart(const FaceHatch& f) {
  for (int c = 0; c < 3; ++c)
    if (f[3 * c + 1] != f[3 * c] || f[3 * c + 2] != f[3 * c]) return false;
  return true;
}
/// The linear map of a one-chart face from its corner 0's frame (scale (d . T1, d . T2), d in the
/// tangent plane) to the chart's values: columns M (1, 0) and M (0, 1).
glm::dmat2 chartMap(const FaceHatch& f, const Triangle& tr, const std::vector<glm::vec3>& p,
                    const std::vector<glm::vec3>& n, const std::vector<glm::vec3>& t1, const std::vector<glm::vec3>& t2,
                    float scale) {
  auto local = [&](int c) {
    glm::dvec3 d = glm::dvec3(p[tr[c]]) - glm::dvec3(p[tr[0]]);
    d -= glm::dot(d, glm::dvec3(n[tr[0]])) * glm::dvec3(n[tr[0]]);
    return double(scale) * glm::dvec2(glm::dot(d, glm::dvec3(t1[tr[0]])), glm::dot(d, glm::dvec3(t2[tr[0]])));
  };
  const glm::dmat2 from(local(1), local(2));
  const glm::dmat2 to(glm::dvec2(f[3]) - glm::dvec2(f[0]), glm::dvec2(f[6]) - glm::dvec2(f[0]));
  return to * glm::inverse(from);
}
} // namespace

TEST_CASE("Seamless hatch coordinates: one chart per face, continuous modulo whole tiles", "[preprocess][hatch]") {
  SECTION("a flat patch with one frame: one linear map, exactly") {
    const TestSurface s = hyperbolicParaboloid(8);
    std::vector<glm::vec3> p = s.mesh.positions;
    for (glm::vec3& v : p) v.z = 0; // flattened
    const std::vector<glm::vec3> n(p.size(), {0, 0, 1}), t1(p.size(), glm::normalize(glm::vec3(1, 1, 0))),
        t2(p.size(), glm::normalize(glm::vec3(-1, 1, 0)));
    const auto h = seamlessHatchCoordinates(p, s.mesh.triangles, n, t1, t2, 3.0F, 5);
    for (std::size_t f = 0; f < h.size(); ++f) {
      REQUIRE(oneChart(h[f]));
      const glm::dmat2 m = chartMap(h[f], s.mesh.triangles[f], p, n, t1, t2, 3.0F);
      CHECK(std::abs(m[0][0] - 1) + std::abs(m[0][1]) + std::abs(m[1][0]) + std::abs(m[1][1] - 1) < 1e-3);
    }
    // Half of the frames flipped (T1 is a line): combing undoes it, still one chart everywhere.
    std::vector<glm::vec3> f1 = t1, f2 = t2;
    for (std::size_t v = 0; v < p.size(); v += 2) f1[v] = -f1[v], f2[v] = -f2[v];
    CHECK(glm::length(setMismatch(seamlessHatchCoordinates(p, s.mesh.triangles, n, f1, f2, 3.0F, 5))) < 1e-5F);
    // No set starts at (0, 0), and another seed moves the whole parametrisation.
    const auto other = seamlessHatchCoordinates(p, s.mesh.triangles, n, t1, t2, 3.0F, 6);
    CHECK(glm::length(apart(h[0][0], other[0][0])) > 1e-3F);
  }
  SECTION("a cylinder, T1 around it: a whole number of tiles around, the same value at a vertex") {
    const TestSurface s = cylinder(1.0, 2.0, 64, 16);
    const auto& tris = s.mesh.triangles;
    const auto h = seamlessHatchCoordinates(s.mesh.positions, tris, s.normal, s.t1, s.t2, 1.0F, 1);
    // Around, the edges ask for 64 chords projected onto the tangent planes, 64 2 sin(pi / 64)
    // cos(pi / 64) = 6.278 tiles in all: a chart modulo tiles must close with a whole number, the
    // nearest being 6, so s runs at 6 / 6.278 of what was asked on every face (within 1%), t (along the
    // axis, no curl) exactly at it. The least squares over the reals, before, could not close
    // at all and spread the 6.28 tiles over the 64 edges as a mismatch between the sets.
    const double around = 64 * 2 * std::sin(M_PI / 64) * std::cos(M_PI / 64);
    std::vector<glm::vec2> at(s.mesh.positions.size(), glm::vec2(NAN));
    for (std::size_t f = 0; f < h.size(); ++f) {
      REQUIRE(oneChart(h[f]));
      const glm::dmat2 m = chartMap(h[f], tris[f], s.mesh.positions, s.normal, s.t1, s.t2, 1.0F);
      CHECK(std::abs(m[0][0]) == Approx(6 / around).epsilon(0.01)); // along the strokes, either way
      CHECK(std::abs(m[1][1]) == Approx(1).epsilon(0.01));
      CHECK(std::abs(m[0][1]) + std::abs(m[1][0]) < 0.01);
      // Every face's value at a vertex the same modulo whole tiles: strokes continue across edges.
      for (int c = 0; c < 3; ++c) {
        glm::vec2& first = at[tris[f][c]];
        if (std::isnan(first.x)) first = h[f][3 * c];
        CHECK(glm::length(apart(first, h[f][3 * c])) < 1e-4F);
      }
    }
  }
}
