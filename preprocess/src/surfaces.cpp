#include "nprt/preprocess/surfaces.hpp"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

namespace nprt::preprocess {

namespace {
constexpr double kPi = std::numbers::pi;

void resize(TestSurface& s, std::size_t n) {
  s.k1.resize(n), s.k2.resize(n), s.t1.resize(n), s.t2.resize(n), s.normal.resize(n);
  s.umbilic.assign(n, 0), s.boundary.assign(n, 0);
}

// Quad grid (i, j) -> i + j * ni, split into two triangles, counter-clockwise for du x dv outward.
void gridTriangles(Mesh& m, int ni, int nj, bool wrapI, bool wrapJ) {
  auto id = [&](int i, int j) { return static_cast<Index>((i % ni) + (j % nj) * ni); };
  for (int j = 0; j < (wrapJ ? nj : nj - 1); ++j)
    for (int i = 0; i < (wrapI ? ni : ni - 1); ++i) {
      const Index a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      m.triangles.push_back({a, b, c});
      m.triangles.push_back({a, c, d});
    }
}
} // namespace

TestSurface sphere(double r, int levels) {
  TestSurface s;
  s.name = "sphere";
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<glm::dvec3> p = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                               {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Triangle> f = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                             {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (auto& q : p) q = glm::normalize(q);
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<Index, Index>, Index> mid;
    auto midpoint = [&](Index a, Index b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      p.push_back(glm::normalize(p[a] + p[b]));
      return mid[key] = static_cast<Index>(p.size() - 1);
    };
    std::vector<Triangle> g;
    for (const Triangle& tr : f) {
      const Index ab = midpoint(tr[0], tr[1]), bc = midpoint(tr[1], tr[2]), ca = midpoint(tr[2], tr[0]);
      g.insert(g.end(),
               {Triangle{tr[0], ab, ca}, Triangle{tr[1], bc, ab}, Triangle{tr[2], ca, bc}, Triangle{ab, bc, ca}});
    }
    f = std::move(g);
  }
  resize(s, p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    s.mesh.positions.emplace_back(p[i] * r);
    s.normal[i] = glm::vec3(p[i]);
    s.k1[i] = s.k2[i] = static_cast<float>(1 / r);
    s.umbilic[i] = 1;
    glm::dvec3 a = std::abs(p[i].x) < 0.57 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    s.t1[i] = glm::vec3(glm::normalize(a - glm::dot(a, p[i]) * p[i]));
    s.t2[i] = glm::cross(s.normal[i], s.t1[i]);
  }
  s.mesh.triangles = std::move(f);
  s.curvatureScale = static_cast<float>(1 / r);
  return s;
}

TestSurface cylinder(double r, double h, int around, int along) {
  TestSurface s;
  s.name = "cylinder";
  const int nj = along + 1;
  resize(s, static_cast<std::size_t>(around) * nj);
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < around; ++i) {
      const double u = 2 * kPi * i / around, z = h * (static_cast<double>(j) / along - 0.5);
      const std::size_t k = static_cast<std::size_t>(i) + static_cast<std::size_t>(j) * around;
      s.mesh.positions.emplace_back(r * std::cos(u), r * std::sin(u), z);
      s.normal[k] = glm::vec3(std::cos(u), std::sin(u), 0);
      s.k1[k] = static_cast<float>(1 / r); // around the axis
      s.t1[k] = glm::vec3(-std::sin(u), std::cos(u), 0);
      s.k2[k] = 0.0F; // along the axis
      s.t2[k] = glm::vec3(0, 0, 1);
      s.boundary[k] = j == 0 || j == along;
    }
  gridTriangles(s.mesh, around, nj, true, false);
  s.curvatureScale = static_cast<float>(1 / r);
  return s;
}

double meanEdgeLength(const Mesh& m) {
  double sum = 0;
  std::size_t n = 0;
  for (const Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k, ++n)
      sum += glm::length(glm::dvec3(m.positions[t[k]]) - glm::dvec3(m.positions[t[(k + 1) % 3]]));
  return n ? sum / static_cast<double>(n) : 0.0;
}

void addNormalNoise(TestSurface& s, double fraction, std::uint64_t seed) {
  const double amplitude = fraction * meanEdgeLength(s.mesh);
  std::uint64_t state = seed;
  for (std::size_t i = 0; i < s.mesh.positions.size(); ++i) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    const double u = static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-52 - 1.0; // [-1, 1)
    s.mesh.positions[i] += static_cast<float>(amplitude * u) * s.normal[i];
  }
}

TestSurface torus(double R, double r, int nu, int nv, double jitter, std::uint64_t seed) {
  TestSurface s;
  s.name = jitter > 0 ? "torus-jittered" : "torus";
  resize(s, static_cast<std::size_t>(nu) * nv);
  std::uint64_t state = seed;
  auto uniform = [&] { // SplitMix64 -> [-1, 1), an explicit, portable mapping
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-52 - 1.0;
  };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double du = jitter * uniform(), dv = jitter * uniform();
      const double u = 2 * kPi * (i + du) / nu, v = 2 * kPi * (j + dv) / nv;
      const std::size_t k = static_cast<std::size_t>(i) + static_cast<std::size_t>(j) * nu;
      s.mesh.positions.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                                    r * std::sin(v));
      s.normal[k] = glm::vec3(std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v));
      // Along the meridian (d/dv): 1/r, always the signed maximum; along the parallel (d/du):
      // cos v / (R + r cos v).
      s.k1[k] = static_cast<float>(1 / r);
      s.t1[k] = glm::vec3(-std::sin(v) * std::cos(u), -std::sin(v) * std::sin(u), std::cos(v));
      s.k2[k] = static_cast<float>(std::cos(v) / (R + r * std::cos(v)));
      s.t2[k] = glm::cross(s.normal[k], s.t1[k]);
    }
  gridTriangles(s.mesh, nu, nv, true, true);
  s.curvatureScale = static_cast<float>(1 / r);
  return s;
}

} // namespace nprt::preprocess
