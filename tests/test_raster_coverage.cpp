// Coverage: watertightness (every pixel of a tiled region covered exactly once), the tie-break
// of GL-RULES.md (left and bottom edges inclusive), culling, and clipping robustness.

#include "raster_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace nprt;
using namespace nprt::test;

namespace {
// A grid of (n+1)^2 jittered vertices over [-m, W+m] x [-m, H+m] (window coordinates, beyond the
// viewport so every pixel is inside), split into triangles with random diagonals.
void jitteredGrid(int w, int h, int n, double jitter, Rng& rng, std::vector<glm::vec4>& pos,
                  std::vector<std::uint32_t>& idx) {
  const double m = 3.0, sx = (w + 2 * m) / n, sy = (h + 2 * m) / n;
  pos.clear();
  idx.clear();
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const bool border = i == 0 || j == 0 || i == n || j == n;
      const double jx = border ? 0 : rng.uniform(-jitter, jitter) * sx,
                   jy = border ? 0 : rng.uniform(-jitter, jitter) * sy;
      pos.push_back(fromWindow(-m + i * sx + jx, -m + j * sy + jy, 0.5, w, h));
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      const bool flip = rng.next() & 1; // random diagonal and random winding of each triangle
      if (flip)
        idx.insert(idx.end(), {a, b, d, a, d, c});
      else
        idx.insert(idx.end(), {a, b, c, b, d, c});
      if (rng.next() & 1) std::swap(idx[idx.size() - 1], idx[idx.size() - 2]);
    }
}
} // namespace

TEST_CASE("Watertight: jittered grids cover every pixel exactly once", "[raster][coverage]") {
  Rng rng{42};
  std::vector<glm::vec4> pos;
  std::vector<std::uint32_t> idx;
  // Sub-pixel triangles (n = 400 over 67 px) up to large ones (n = 3), with vertices snapped to
  // pixel centres and edges through them (jitter 0, integer + 0.5 grid) as well.
  for (int n : {3, 10, 57, 400}) {
    // Below 1/4 of the spacing in x and y no triangle can fold over (its area stays positive).
    for (double jitter : {0.0, 0.1, 0.24}) {
      INFO("n = " << n << ", jitter = " << jitter);
      jitteredGrid(67, 45, n, jitter, rng, pos, idx);
      const auto counts = coverageCounts(67, 45, pos, idx);
      int wrong = 0;
      for (int c : counts) wrong += c != 1;
      CHECK(wrong == 0);
    }
  }
}

TEST_CASE("Watertight: fans of random triangles around shared vertices", "[raster][coverage]") {
  Rng rng{7};
  const int w = 64, h = 64;
  for (int trial = 0; trial < 20; ++trial) {
    // A fan around a random centre with k spokes out to a box enclosing the viewport: the union is
    // the box, so every pixel is covered once.
    const double cx = rng.uniform(0, w), cy = rng.uniform(0, h);
    const int k = 3 + static_cast<int>(rng.next() % 40);
    std::vector<glm::vec4> pos{fromWindow(cx, cy, 0.5, w, h)};
    std::vector<double> angles;
    for (int i = 0; i < k; ++i) angles.push_back(rng.uniform(0, 2 * M_PI));
    std::sort(angles.begin(), angles.end());
    // Spokes end on a circle of radius 200 around the centre: it encloses the viewport.
    for (double a : angles) pos.push_back(fromWindow(cx + 200 * std::cos(a), cy + 200 * std::sin(a), 0.5, w, h));
    std::vector<std::uint32_t> idx;
    for (int i = 0; i < k; ++i) idx.insert(idx.end(), {0u, 1u + i, 1u + (i + 1) % k});
    // The fan is the polygon through the spoke ends; pixels outside it get 0, inside exactly 1.
    const auto counts = coverageCounts(w, h, pos, idx);
    int many = 0, covered = 0;
    for (int c : counts) many += c > 1, covered += c == 1;
    CHECK(many == 0);
    // Any angular gap below pi keeps the fan around the whole viewport (radius 200 >> 64 sqrt 2).
    double gap = angles.front() + 2 * M_PI - angles.back();
    for (std::size_t i = 1; i < angles.size(); ++i) gap = std::max(gap, angles[i] - angles[i - 1]);
    if (gap < 2.0) CHECK(covered == w * h);
  }
}

TEST_CASE("Tie-break: a square with edges through pixel centres lights its left and bottom edges",
          "[raster][coverage]") {
  // Square from pixel centre (2, 3) to pixel centre (6, 8): x in [2.5, 6.5], y in [3.5, 8.5].
  // Left (x = 2) and bottom (y = 3) columns/rows lit, right (x = 6) and top (y = 8) not:
  // pixels x in [2, 5], y in [3, 7].
  const int w = 10, h = 12;
  const glm::vec4 p00 = fromWindow(2.5, 3.5, 0.5, w, h), p10 = fromWindow(6.5, 3.5, 0.5, w, h);
  const glm::vec4 p01 = fromWindow(2.5, 8.5, 0.5, w, h), p11 = fromWindow(6.5, 8.5, 0.5, w, h);
  const std::vector<glm::vec4> pos{p00, p10, p11, p01};
  // Both diagonals, both windings, and every rotation of the vertex order.
  const std::vector<std::vector<std::uint32_t>> splits = {{0, 1, 2, 0, 2, 3}, {0, 2, 1, 0, 3, 2}, {1, 2, 3, 1, 3, 0},
                                                          {1, 3, 2, 1, 0, 3}, {2, 0, 1, 3, 0, 2}, {1, 0, 2, 2, 0, 3},
                                                          {3, 1, 2, 0, 1, 3}, {2, 3, 0, 0, 1, 2}};
  for (const auto& idx : splits) {
    const auto counts = coverageCounts(w, h, pos, idx);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        INFO("pixel " << x << ", " << y);
        const int expected = x >= 2 && x <= 5 && y >= 3 && y <= 7 ? 1 : 0;
        CHECK(counts[y * w + x] == expected);
      }
  }
}

TEST_CASE("Tie-break: single triangles with horizontal and vertical edges through centres", "[raster][coverage]") {
  const int w = 8, h = 8;
  // Right triangle, legs along the bottom row y = 1.5 and the left column x = 1.5, hypotenuse
  // from (5.5, 1.5) to (1.5, 5.5) through pixel centres too (x + y = 7): a top-right edge, not owned.
  for (bool ccw : {true, false}) {
    std::vector<glm::vec4> pos{fromWindow(1.5, 1.5, 0.5, w, h), fromWindow(5.5, 1.5, 0.5, w, h),
                               fromWindow(1.5, 5.5, 0.5, w, h)};
    std::vector<std::uint32_t> idx = ccw ? std::vector<std::uint32_t>{0, 1, 2} : std::vector<std::uint32_t>{0, 2, 1};
    const auto counts = coverageCounts(w, h, pos, idx);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        INFO("pixel " << x << ", " << y << (ccw ? " ccw" : " cw"));
        const int expected = x >= 1 && y >= 1 && x + y < 6 ? 1 : 0; // centre (x+.5)+(y+.5) < 7
        CHECK(counts[y * w + x] == expected);
      }
    // Mirrored: legs on the top row and right column are top and right edges, not owned.
    pos = {fromWindow(5.5, 5.5, 0.5, w, h), fromWindow(1.5, 5.5, 0.5, w, h), fromWindow(5.5, 1.5, 0.5, w, h)};
    const auto mirrored = coverageCounts(w, h, pos, idx);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        INFO("mirrored pixel " << x << ", " << y);
        // Inside: x + y >= 6 (the hypotenuse is now a bottom-left edge, owned), x < 5, y < 5.
        const int expected = x <= 4 && y <= 4 && x + y >= 6 ? 1 : 0;
        CHECK(mirrored[y * w + x] == expected);
      }
  }
}

TEST_CASE("Culling: back faces are clockwise in window coordinates", "[raster][coverage]") {
  const int w = 8, h = 8;
  const std::vector<glm::vec4> pos{fromWindow(0, 0, 0.5, w, h), fromWindow(8, 0, 0.5, w, h),
                                   fromWindow(0, 8, 0.5, w, h)};
  auto sum = [](const std::vector<int>& c) {
    int s = 0;
    for (int v : c) s += v;
    return s;
  };
  CHECK(sum(coverageCounts(w, h, pos, {0, 1, 2}, raster::CullMode::Back)) == 28); // centres with x + y + 1 < 8
  CHECK(sum(coverageCounts(w, h, pos, {0, 2, 1}, raster::CullMode::Back)) == 0);
  CHECK(sum(coverageCounts(w, h, pos, {0, 1, 2}, raster::CullMode::Front)) == 0);
  CHECK(sum(coverageCounts(w, h, pos, {0, 2, 1}, raster::CullMode::None)) == 28);
}

namespace {
// Reference for clipped triangles: clip in double against z >= -w, project, and decide for each
// pixel centre whether it is inside the projected polygon. Pixels within 4e-3 px of an edge are
// left out: snapping moves each vertex by up to sqrt(2)/512 = 2.8e-3 px, float clipping and
// projection add well under 1e-3 px at these sizes.
struct RefPoly {
  std::vector<glm::dvec2> p;
};
RefPoly clipNearAndProject(const std::vector<glm::dvec4>& tri, int w, int h) {
  std::vector<glm::dvec4> out;
  for (std::size_t i = 0; i < tri.size(); ++i) {
    const glm::dvec4 s = tri[i], e = tri[(i + 1) % tri.size()];
    const double ds = s.z + s.w, de = e.z + e.w;
    if (ds >= 0) out.push_back(s);
    if ((ds >= 0) != (de >= 0)) out.push_back(s + ds / (ds - de) * (e - s));
  }
  RefPoly r;
  for (const auto& c : out) r.p.push_back({(c.x / c.w + 1) * w / 2, (c.y / c.w + 1) * h / 2});
  return r;
}
// +1 inside, -1 outside, 0 within eps of the boundary.
int classify(const RefPoly& poly, glm::dvec2 q, double eps) {
  double area = 0;
  for (std::size_t i = 0; i < poly.p.size(); ++i) {
    const auto a = poly.p[i], b = poly.p[(i + 1) % poly.p.size()];
    area += a.x * b.y - b.x * a.y;
  }
  const double s = area > 0 ? 1 : -1;
  int result = 1;
  for (std::size_t i = 0; i < poly.p.size(); ++i) {
    const auto a = poly.p[i], b = poly.p[(i + 1) % poly.p.size()];
    const double d = s * ((b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x)) / glm::length(b - a);
    if (d < -eps) return -1;
    if (d < eps) result = 0;
  }
  return result;
}
} // namespace

TEST_CASE("Clipping: triangles crossing the near plane cover exactly their visible part", "[raster][clip]") {
  Rng rng{99};
  const int w = 48, h = 40;
  int compared = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<glm::dvec4> tri;
    for (int k = 0; k < 3; ++k) {
      // Eye-space point with z in [-4, 1.5] (some behind the eye), perspective projection with
      // near 0.1, far 100, 90 degree field of view.
      const double xe = rng.uniform(-3, 3), ye = rng.uniform(-3, 3), ze = rng.uniform(-4, 1.5);
      const double n = 0.1, f = 100;
      tri.push_back({xe, ye, -(f + n) / (f - n) * ze - 2 * f * n / (f - n), -ze});
    }
    std::vector<glm::vec4> pos;
    for (const auto& c : tri) pos.emplace_back(c);
    const auto counts = coverageCounts(w, h, pos, {0, 1, 2});
    const RefPoly ref = clipNearAndProject(tri, w, h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const int cls = ref.p.size() >= 3 ? classify(ref, {x + 0.5, y + 0.5}, 4e-3) : -1;
        if (cls == 0) continue;
        INFO("trial " << trial << " pixel " << x << ", " << y);
        CHECK(counts[y * w + x] == (cls > 0 ? 1 : 0));
        ++compared;
      }
  }
  CHECK(compared > 200 * w * h * 9 / 10);
}

TEST_CASE("Clipping: behind the eye, huge, near-zero w, NaN and infinite vertices", "[raster][clip]") {
  const int w = 16, h = 16;
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  auto total = [&](std::vector<glm::vec4> pos) {
    int s = 0;
    for (int c : coverageCounts(w, h, pos, {0, 1, 2})) {
      CHECK(c <= 1);
      s += c;
    }
    return s;
  };
  CHECK(total({{0, 0, 2, -1}, {1, 0, 2, -1}, {0, 1, 2, -1}}) == 0);                         // entirely behind the eye
  CHECK(total({{-1e30F, -1e30F, 0, 1}, {1e30F, -1e30F, 0, 1}, {0, 1e30F, 0, 1}}) == w * h); // huge: covers all
  CHECK(total({{-1, -1, 0, 1e-30F}, {1, -1, 0, 1e-30F}, {0, 1, 0, 1e-30F}}) == 0);          // w ~ 0: clipped away
  CHECK(total({{-1, -1, 0, 1}, {1, -1, 0, 1}, {0, 1, 0, 1e-7F}}) <= w * h);                 // one w ~ 0
  CHECK(total({{nan, 0, 0, 1}, {1, 0, 0, 1}, {0, 1, 0, 1}}) == 0);
  CHECK(total({{0, 0, 0, 1}, {inf, 0, 0, 1}, {0, 1, 0, 1}}) == 0);
  CHECK(total({{0, 0, 0, nan}, {1, 0, 0, nan}, {0, 1, 0, nan}}) == 0);
  CHECK(total({{0, 0, 0, 1}, {0, 0, 0, 1}, {0, 1, 0, 1}}) == 0);         // degenerate
  CHECK(total({{-1, -1, 0, 1}, {3, -1, 0, 1}, {-1, 3, 0, 1}}) == w * h); // covers the viewport
}
