#include "nprt/surfaces/surfaces.hpp"

#include "nprt/core/error.hpp"
#include "nprt/core/random.hpp"
#include "nprt/preprocess/curvature.hpp"
#include "nprt/preprocess/icosphere.hpp"
#include "nprt/preprocess/symmetric2.hpp"
#include "triangulate.hpp"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <string>

namespace nprt::surfaces {

using namespace preprocess;

namespace {
using V3 = glm::dvec3;
constexpr double kPi = std::numbers::pi;
constexpr double kJitter = 0.3; // of a grid step, CURVATURE.md's "reference figures"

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

// Stores vertex k's exact curvature from its shape operator, the symmetric form
// [[p, q], [q, r]] of k(t) in the orthonormal tangent frame (e1, e2) of the unit normal n.
void storePrincipal(TestSurface& s, std::size_t k, const V3& n, const V3& e1, const V3& e2, double p, double q,
                    double r) {
  const Symmetric2Eigen eig = symmetricEigen2(p, q, r);
  const V3 t1 = glm::normalize(eig.e1.x * e1 + eig.e1.y * e2);
  s.normal[k] = glm::vec3(n);
  s.k1[k] = static_cast<float>(eig.l1), s.k2[k] = static_cast<float>(eig.l2);
  s.t1[k] = glm::vec3(t1), s.t2[k] = glm::vec3(glm::cross(n, t1));
  s.umbilic[k] = eig.half() <= 1e-9 * (std::abs((p + r) / 2) + 1e-12);
}

V3 anyTangent(const V3& n) {
  const V3 a = std::abs(n.x) < 0.57 ? V3(1, 0, 0) : V3(0, 1, 0);
  return glm::normalize(a - glm::dot(a, n) * n);
}

// A jittered grid must stay an embedding of the surface: where the jitter folds a triangle
// (`folded` says so from the current offsets), the offsets of its corners are halved, round after
// round, until no triangle is folded; at worst the regular grid comes back. Up to 0.3 grid steps
// per parameter, two or three corners moving towards each other can cross an edge of a
// right-angled grid triangle (altitude 1/sqrt 2 of a step).
template <class Folded>
void unfoldJitter(std::vector<glm::dvec2>& offset, const std::vector<Triangle>& triangles, Folded folded) {
  std::vector<std::uint8_t> halve(offset.size());
  for (int round = 0; round < 64; ++round) {
    std::fill(halve.begin(), halve.end(), 0);
    bool any = false;
    for (const Triangle& t : triangles)
      if (folded(t)) {
        any = true;
        for (Index v : t) halve[v] = 1;
      }
    if (!any) return;
    for (std::size_t v = 0; v < offset.size(); ++v)
      if (halve[v]) offset[v] *= 0.5;
  }
  std::fill(offset.begin(), offset.end(), glm::dvec2(0.0));
}

// Folded in a parameter plane: non-positive area, edges taken modulo the period of a closed axis.
bool foldedInPlane(const Triangle& t, const std::vector<glm::dvec2>& grid, const std::vector<glm::dvec2>& offset,
                   glm::dvec2 period) {
  auto edge = [&](Index a, Index b) {
    glm::dvec2 d = (grid[b] + offset[b]) - (grid[a] + offset[a]);
    for (int k = 0; k < 2; ++k)
      if (period[k] > 0) d[k] -= period[k] * std::round(d[k] / period[k]);
    return d;
  };
  const glm::dvec2 e1 = edge(t[0], t[1]), e2 = edge(t[0], t[2]);
  return e1.x * e2.y - e1.y * e2.x <= 0;
}

// RMS |k| over interior vertices: the scale of a surface without one radius (CURVATURE.md).
float rmsCurvature(const TestSurface& s) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.k1.size(); ++i)
    if (!s.boundary[i]) sum += (double(s.k1[i]) * s.k1[i] + double(s.k2[i]) * s.k2[i]) / 2, ++n;
  return static_cast<float>(std::sqrt(sum / static_cast<double>(std::max<std::size_t>(n, 1))));
}

// Unit-sphere vertices and triangles: the subdivided icosahedron, jittered on the sphere, or as
// many uniform random points with their convex hull.
Mesh unitSphere(int levels, Sampling sampling, std::uint64_t seed) {
  Icosphere ico = icosphere(levels);
  std::vector<V3>& p = ico.positions;
  std::vector<Triangle>& f = ico.triangles;
  SplitMix64 random{seed};
  Mesh m;
  if (sampling == Sampling::Irregular) {
    for (V3& q : p) { // uniform on the sphere: z uniform in [-1, 1] (Archimedes), longitude uniform
      const double z = random.uniform(-1, 1), phi = random.uniform(0, 2 * kPi), rho = std::sqrt(1 - z * z);
      q = V3(rho * std::cos(phi), rho * std::sin(phi), z);
    }
    f = sphereHull(p);
  } else if (sampling == Sampling::Jittered) {
    Mesh grid;
    grid.positions.assign(p.begin(), p.end());
    grid.triangles = f;
    const double step = meanEdgeLength(grid);
    std::vector<glm::dvec2> offset(p.size());
    for (auto& o : offset) o.x = random.uniform(-1, 1), o.y = random.uniform(-1, 1);
    const std::vector<V3> base = p;
    auto moved = [&](Index v) {
      const V3 a = anyTangent(base[v]), b = glm::cross(base[v], a);
      return glm::normalize(base[v] + kJitter * step * (offset[v].x * a + offset[v].y * b));
    };
    unfoldJitter(offset, f, [&](const Triangle& t) { // folded: its normal points into the sphere
      const V3 a = moved(t[0]), b = moved(t[1]), c = moved(t[2]);
      return glm::dot(glm::cross(b - a, c - a), a + b + c) <= 0;
    });
    for (Index v = 0; v < p.size(); ++v) p[v] = moved(v);
  }
  for (const V3& q : p) m.positions.emplace_back(q);
  m.triangles = std::move(f);
  return m;
}

// z = f(x, y) over [-1, 1]^2 with its derivatives (fx, fy, fxx, fxy, fyy).
struct MongeDerivatives {
  double f, fx, fy, fxx, fxy, fyy;
};
using MongeFunction = std::function<MongeDerivatives(double, double)>;

TestSurface mongePatch(std::string name, int n, Sampling sampling, std::uint64_t seed, const MongeFunction& f) {
  TestSurface s;
  s.name = std::move(name);
  const double step = 2.0 / (n - 1);
  std::vector<glm::dvec2> xy;
  std::vector<std::uint8_t> onBoundary;
  SplitMix64 random{seed};
  if (sampling == Sampling::Irregular) { // the square's boundary evenly, the inside at random
    for (int side = 0; side < 4; ++side)
      for (int i = 0; i < n - 1; ++i) {
        const double a = -1 + step * i;
        const glm::dvec2 q = side == 0   ? glm::dvec2(a, -1)
                             : side == 1 ? glm::dvec2(1, a)
                             : side == 2 ? glm::dvec2(-a, 1)
                                         : glm::dvec2(-1, -a);
        xy.push_back(q), onBoundary.push_back(1);
      }
    while (xy.size() < static_cast<std::size_t>(n) * n) {
      const double x = random.uniform(-1, 1), y = random.uniform(-1, 1);
      if (std::abs(x) < 1 - 0.25 * step && std::abs(y) < 1 - 0.25 * step)
        xy.emplace_back(x, y), onBoundary.push_back(0);
    }
    s.mesh.triangles = delaunayPlane(xy, 0, 0);
  } else {
    std::vector<glm::dvec2> offset;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const bool edge = i == 0 || j == 0 || i == n - 1 || j == n - 1;
        xy.emplace_back(-1 + step * i, -1 + step * j), onBoundary.push_back(edge);
        offset.emplace_back(0.0, 0.0);
        if (sampling == Sampling::Jittered && !edge) {
          offset.back().x = kJitter * step * random.uniform(-1, 1);
          offset.back().y = kJitter * step * random.uniform(-1, 1);
        }
      }
    gridTriangles(s.mesh, n, n, false, false);
    unfoldJitter(offset, s.mesh.triangles,
                 [&](const Triangle& t) { return foldedInPlane(t, xy, offset, glm::dvec2(0.0)); });
    for (std::size_t k = 0; k < xy.size(); ++k) xy[k] += offset[k];
  }
  resize(s, xy.size());
  for (std::size_t k = 0; k < xy.size(); ++k) {
    const MongeDerivatives d = f(xy[k].x, xy[k].y);
    s.mesh.positions.emplace_back(xy[k].x, xy[k].y, d.f);
    s.boundary[k] = onBoundary[k];
    // Tangents X_x = (1, 0, fx), X_y = (0, 1, fy); normal (-fx, -fy, 1) / W (up: counter-clockwise).
    const V3 Xx(1, 0, d.fx), Xy(0, 1, d.fy);
    const double W = std::sqrt(1 + d.fx * d.fx + d.fy * d.fy);
    const V3 nrm = V3(-d.fx, -d.fy, 1) / W;
    const double L = d.fxx / W, M = d.fxy / W, N = d.fyy / W; // II in the (X_x, X_y) basis
    // The orthonormal frame in parameter coordinates: c = I^-1 (X_x . e, X_y . e).
    const V3 e1 = glm::normalize(Xx), e2 = glm::cross(nrm, e1);
    const double E = glm::dot(Xx, Xx), F = glm::dot(Xx, Xy), G = glm::dot(Xy, Xy), det = E * G - F * F;
    auto coords = [&](const V3& e) {
      const double a = glm::dot(Xx, e), b = glm::dot(Xy, e);
      return glm::dvec2((G * a - F * b) / det, (E * b - F * a) / det);
    };
    const glm::dvec2 c1 = coords(e1), c2 = coords(e2);
    auto II = [&](const glm::dvec2& a, const glm::dvec2& b) {
      return a.x * (L * b.x + M * b.y) + a.y * (M * b.x + N * b.y);
    };
    // II measures bending towards the normal; convex (bending away) is positive: k = -II.
    storePrincipal(s, k, nrm, e1, e2, -II(c1, c1), -II(c1, c2), -II(c2, c2));
  }
  s.curvatureScale = rmsCurvature(s);
  return s;
}

} // namespace

Sampling parseSampling(std::string_view name) {
  if (name == "regular") return Sampling::Regular;
  if (name == "jittered") return Sampling::Jittered;
  if (name == "irregular") return Sampling::Irregular;
  throw Error("expected a sampling regular, jittered or irregular, found '" + std::string(name) + "'");
}

const char* samplingName(Sampling s) {
  return s == Sampling::Regular ? "regular" : s == Sampling::Jittered ? "jittered" : "irregular";
}

TestSurface sphere(double r, int levels, Sampling sampling, std::uint64_t seed) {
  TestSurface s;
  s.name = "sphere";
  const Mesh unit = unitSphere(levels, sampling, seed);
  resize(s, unit.positions.size());
  for (std::size_t i = 0; i < unit.positions.size(); ++i) {
    const V3 q = glm::normalize(V3(unit.positions[i]));
    s.mesh.positions.emplace_back(q * r);
    const V3 a = anyTangent(q);
    storePrincipal(s, i, q, a, glm::cross(q, a), 1 / r, 0, 1 / r);
    s.umbilic[i] = 1;
  }
  s.mesh.triangles = unit.triangles;
  s.curvatureScale = static_cast<float>(1 / r);
  return s;
}

TestSurface ellipsoid(double a, double b, double c, int levels, Sampling sampling, std::uint64_t seed) {
  TestSurface s;
  s.name = "ellipsoid";
  const Mesh unit = unitSphere(levels, sampling, seed);
  resize(s, unit.positions.size());
  const V3 hessian(2 / (a * a), 2 / (b * b), 2 / (c * c)); // of F = x^2/a^2 + y^2/b^2 + z^2/c^2 - 1
  for (std::size_t i = 0; i < unit.positions.size(); ++i) {
    const V3 q = glm::normalize(V3(unit.positions[i]));
    const V3 p(a * q.x, b * q.y, c * q.z);
    s.mesh.positions.emplace_back(p);
    // On F = 0 with n = grad F / |grad F|: k(t) = t^T Hess(F) t / |grad F| (convex positive).
    const V3 grad = hessian * p;
    const double g = glm::length(grad);
    const V3 n = grad / g, e1 = anyTangent(n), e2 = glm::cross(n, e1);
    auto form = [&](const V3& x, const V3& y) { return glm::dot(x, hessian * y) / g; };
    storePrincipal(s, i, n, e1, e2, form(e1, e1), form(e1, e2), form(e2, e2));
  }
  s.mesh.triangles = unit.triangles;
  s.curvatureScale = rmsCurvature(s);
  return s;
}

TestSurface cylinder(double r, double h, int around, int along, Sampling sampling, std::uint64_t seed) {
  TestSurface s;
  s.name = "cylinder";
  std::vector<glm::dvec2> uz; // (u, z)
  std::vector<std::uint8_t> onBoundary;
  SplitMix64 random{seed};
  const double du = 2 * kPi / around, dz = h / along;
  if (sampling == Sampling::Irregular) { // the two rims evenly, the rest uniform in area
    for (int j : {0, along})
      for (int i = 0; i < around; ++i)
        uz.emplace_back(du * i, h * (static_cast<double>(j) / along - 0.5)), onBoundary.push_back(1);
    while (uz.size() < static_cast<std::size_t>(around) * (along + 1)) {
      const double u = random.uniform(0, 2 * kPi), z = random.uniform(-h / 2, h / 2);
      if (std::abs(z) < h / 2 - 0.25 * dz) uz.emplace_back(u, z), onBoundary.push_back(0);
    }
    std::vector<glm::dvec2> plane;
    for (const auto& q : uz) plane.emplace_back(r * q.x, q.y); // arc length around
    s.mesh.triangles = delaunayPlane(plane, 2 * kPi * r, 0);
  } else {
    std::vector<glm::dvec2> offset;
    for (int j = 0; j <= along; ++j)
      for (int i = 0; i < around; ++i) {
        const bool rim = j == 0 || j == along;
        uz.emplace_back(du * i, h * (static_cast<double>(j) / along - 0.5)), onBoundary.push_back(rim);
        offset.emplace_back(0.0, 0.0);
        if (sampling == Sampling::Jittered) {
          offset.back().x = kJitter * du * random.uniform(-1, 1);
          if (!rim) offset.back().y = kJitter * dz * random.uniform(-1, 1);
        }
      }
    gridTriangles(s.mesh, around, along + 1, true, false);
    unfoldJitter(offset, s.mesh.triangles,
                 [&](const Triangle& t) { return foldedInPlane(t, uz, offset, glm::dvec2(2 * kPi, 0.0)); });
    for (std::size_t k = 0; k < uz.size(); ++k) uz[k] += offset[k];
  }
  resize(s, uz.size());
  for (std::size_t k = 0; k < uz.size(); ++k) {
    const double u = uz[k].x;
    s.mesh.positions.emplace_back(r * std::cos(u), r * std::sin(u), uz[k].y);
    const V3 n(std::cos(u), std::sin(u), 0), around3(-std::sin(u), std::cos(u), 0), axis(0, 0, 1);
    storePrincipal(s, k, n, around3, axis, 1 / r, 0, 0); // 1/r around the axis, 0 along it
    s.boundary[k] = onBoundary[k];
  }
  s.curvatureScale = static_cast<float>(1 / r);
  return s;
}

TestSurface torus(double R, double r, int nu, int nv, Sampling sampling, std::uint64_t seed) {
  if (sampling != Sampling::Irregular) return torus(R, r, nu, nv, sampling == Sampling::Jittered ? kJitter : 0.0, seed);
  TestSurface s;
  s.name = "torus-irregular";
  SplitMix64 random{seed};
  std::vector<glm::dvec2> uv, plane;
  while (uv.size() < static_cast<std::size_t>(nu) * nv) {
    // Uniform in area: the area element is (R + r cos v) r du dv; v by rejection.
    const double u = random.uniform(0, 2 * kPi), v = random.uniform(0, 2 * kPi);
    if (random.uniform() * (R + r) < R + r * std::cos(v)) uv.emplace_back(u, v), plane.emplace_back(R * u, r * v);
  }
  s.mesh.triangles = delaunayPlane(plane, 2 * kPi * R, 2 * kPi * r);
  resize(s, uv.size());
  for (std::size_t k = 0; k < uv.size(); ++k) {
    const double u = uv[k].x, v = uv[k].y;
    s.mesh.positions.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                                  r * std::sin(v));
    const V3 n(std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v));
    const V3 meridian(-std::sin(v) * std::cos(u), -std::sin(v) * std::sin(u), std::cos(v));
    storePrincipal(s, k, n, meridian, glm::cross(n, meridian), 1 / r, 0, std::cos(v) / (R + r * std::cos(v)));
  }
  s.curvatureScale = static_cast<float>(1 / r);
  return s;
}

TestSurface torus(double R, double r, int nu, int nv, double jitter, std::uint64_t seed) {
  TestSurface s;
  s.name = jitter > 0 ? "torus-jittered" : "torus";
  resize(s, static_cast<std::size_t>(nu) * nv);
  SplitMix64 random{seed};
  std::vector<glm::dvec2> grid, offset; // in grid steps
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      grid.emplace_back(i, j);
      const double du = jitter * random.uniform(-1, 1), dv = jitter * random.uniform(-1, 1);
      offset.emplace_back(du, dv);
    }
  gridTriangles(s.mesh, nu, nv, true, true);
  unfoldJitter(offset, s.mesh.triangles, [&](const Triangle& t) { return foldedInPlane(t, grid, offset, {nu, nv}); });
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const std::size_t k = static_cast<std::size_t>(i) + static_cast<std::size_t>(j) * nu;
      const double u = 2 * kPi * (i + offset[k].x) / nu, v = 2 * kPi * (j + offset[k].y) / nv;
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
  s.curvatureScale = static_cast<float>(1 / r);
  return s;
}

TestSurface hyperbolicParaboloid(int n, Sampling sampling, std::uint64_t seed) {
  return mongePatch("hyperbolic-paraboloid", n, sampling, seed,
                    [](double x, double y) { return MongeDerivatives{(x * x - y * y) / 2, x, -y, 1, 0, -1}; });
}

TestSurface monkeySaddle(int n, Sampling sampling, std::uint64_t seed) {
  return mongePatch("monkey-saddle", n, sampling, seed, [](double x, double y) {
    return MongeDerivatives{x * x * x - 3 * x * y * y, 3 * x * x - 3 * y * y, -6 * x * y, 6 * x, -6 * y, -6 * x};
  });
}

TestSurface gaussianBump(int n, double height, double sigma, Sampling sampling, std::uint64_t seed) {
  return mongePatch("gaussian-bump", n, sampling, seed, [=](double x, double y) {
    const double s2 = sigma * sigma, f = height * std::exp(-(x * x + y * y) / (2 * s2));
    return MongeDerivatives{
        f, -x / s2 * f, -y / s2 * f, (x * x / s2 - 1) / s2 * f, x * y / (s2 * s2) * f, (y * y / s2 - 1) / s2 * f};
  });
}

TestSurface corrugated(int n, double amplitude, double frequency, Sampling sampling, std::uint64_t seed) {
  return mongePatch("corrugated", n, sampling, seed, [=](double x, double) {
    const double c = std::cos(frequency * x), s = std::sin(frequency * x);
    return MongeDerivatives{amplitude * c, -amplitude * frequency * s, 0, -amplitude * frequency * frequency * c, 0, 0};
  });
}

const std::vector<std::string_view>& testSurfaceNames() {
  static const std::vector<std::string_view> names = {
      "sphere", "ellipsoid", "cylinder", "torus", "hyperbolic-paraboloid", "monkey-saddle"};
  return names;
}

TestSurface testSurface(std::string_view name, int level, Sampling sampling, std::uint64_t seed) {
  const int s = 1 << level;
  TestSurface t;
  if (name == "sphere")
    t = sphere(1.0, 3 + level, sampling, seed); // 642 .. 10,242 vertices
  else if (name == "ellipsoid")
    t = ellipsoid(2, 1.5, 1, 3 + level, sampling, seed); // the same
  else if (name == "cylinder")
    t = cylinder(1, 4, 48 * s, 16 * s, sampling, seed); // 816 .. 12,480
  else if (name == "torus")
    t = torus(3, 1, 48 * s, 16 * s, sampling, seed); // 768 .. 12,288
  else if (name == "hyperbolic-paraboloid")
    t = hyperbolicParaboloid(32 * s + 1, sampling, seed); // 1,089 .. 16,641
  else if (name == "monkey-saddle")
    t = monkeySaddle(32 * s + 1, sampling, seed);
  else
    throw Error("expected a test surface sphere, ellipsoid, cylinder, torus, hyperbolic-paraboloid or monkey-saddle, "
                "found '" +
                std::string(name) + "'");
  t.name = std::string(name);
  return t;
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
  SplitMix64 random{seed};
  for (std::size_t i = 0; i < s.mesh.positions.size(); ++i)
    s.mesh.positions[i] += static_cast<float>(amplitude * random.uniform(-1, 1)) * s.normal[i];
}

CurvatureError curvatureError(const TestSurface& t, const Curvature& c) {
  CurvatureError e;
  double s1 = 0, s2 = 0, sb = 0;
  std::size_t n = 0, nb = 0;
  std::vector<double> angles;
  for (std::size_t i = 0; i < c.k1.size(); ++i) {
    e.invalid += !c.valid[i];
    const double d1 = double(c.k1[i]) - t.k1[i], d2 = double(c.k2[i]) - t.k2[i];
    if (t.boundary[i]) {
      sb += d1 * d1, ++nb;
      continue;
    }
    s1 += d1 * d1, s2 += d2 * d2, ++n;
    if (!t.umbilic[i] && std::abs(t.k1[i] - t.k2[i]) > 0.05F * t.curvatureScale) {
      // atan2(|a x b|, |a . b|): accurate for small angles, where acos(a . b) in float is not.
      const V3 a(c.t1[i]), b(t.t1[i]);
      angles.push_back(std::atan2(glm::length(glm::cross(a, b)), std::abs(glm::dot(a, b))) * 180.0 / kPi);
    }
  }
  auto rms = [&](double sum, std::size_t count) {
    return count ? std::sqrt(sum / static_cast<double>(count)) / t.curvatureScale : 0.0;
  };
  e.k1Rms = rms(s1, n), e.k2Rms = rms(s2, n), e.k1RmsBoundary = rms(sb, nb);
  std::sort(angles.begin(), angles.end());
  e.directionSamples = angles.size();
  if (!angles.empty()) {
    e.t1Median = angles[angles.size() / 2];
    e.t1P95 = angles[std::min(angles.size() - 1, angles.size() * 95 / 100)];
    e.t1Above10 = static_cast<double>(std::count_if(angles.begin(), angles.end(), [](double a) { return a > 10; })) /
                  static_cast<double>(angles.size());
  }
  return e;
}

} // namespace nprt::surfaces
