// Triangle setup (setup.hpp's setupTriangles, written once over the lane type) at both widths,
// 4 and 1 (the AVX2 build's deferred queue and one triangle at a time, lanes.hpp), compiled here
// for AVX2 as the CPU backend's second build is (isa.hpp), against setup as GL-RULES.md states it,
// written out one triangle at a time in this file (det of the snapped vertices, the cull, the
// pixel bounds, the edge functions with llvmpipe's left-and-bottom ownership, a pixel-centre
// search for bounds of at most 4 centres, the planes in double): for random triangles of every
// kind (pixel-sized with vertices on pixel centres, so edges pass through them; thin; large out to
// the guard band; degenerate), under every cull mode and polygon offset, the same triangles are
// accepted and every field of their records has those bits (without interpolation's fields, for a
// shader that reads no varyings, every other field).

#include "nprt/core/random.hpp"
#include "nprt/raster/state.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define NPRT_BUILD_AVX2 1
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#include "nprt/raster/setup.hpp"
namespace {
using nprt::raster::DrawState, nprt::raster::ProjectedVertex, nprt::raster::SetupTriangle, nprt::raster::Viewport;
// Both widths, compiled for AVX2 (a baseline function cannot inline them).
template <bool kBarycentric> unsigned four(const ProjectedVertex* const (&v)[4][3], int count, const Viewport& vp,
                                           const DrawState& state, bool d32f, const std::uint32_t (&ids)[4],
                                           SetupTriangle<1>* out) {
  return nprt::raster::setupTriangles<nprt::raster::Lanes<4>, kBarycentric>(v, count, vp, state, d32f, ids, out);
}
template <bool kBarycentric> bool one(const ProjectedVertex (&t)[3], const Viewport& vp, const DrawState& state,
                                      bool d32f, std::uint32_t id, SetupTriangle<1>& out) {
  const ProjectedVertex* const v[1][3] = {{&t[0], &t[1], &t[2]}};
  return nprt::raster::setupTriangles<nprt::raster::Lanes<1>, kBarycentric>(v, 1, vp, state, d32f, {id}, &out) != 0;
}
} // namespace
#pragma GCC pop_options
#define NPRT_TEST_WIDE_SETUP 1
#endif

#if defined(NPRT_TEST_WIDE_SETUP)
using namespace nprt;
using namespace nprt::raster;

namespace {

// Everything setup writes of a triangle's record, field by field (bits, not values: -0 and NaN
// would count).
template <class T> bool sameBits(const T& a, const T& b) { return std::memcmp(&a, &b, sizeof a) == 0; }
std::string differences(const SetupTriangle<1>& a, const SetupTriangle<1>& b, bool barycentric = true) {
  std::string d;
  auto check = [&](bool same, const char* name) {
    if (!same) d += std::string(" ") + name;
  };
  for (int e = 0; e < 3; ++e) check(sameBits(a.edge[e], b.edge[e]), "edge");
  check(a.minX == b.minX && a.minY == b.minY && a.maxX == b.maxX && a.maxY == b.maxY, "bounds");
  check(sameBits(a.z0, b.z0) && sameBits(a.dzdx, b.dzdx) && sameBits(a.dzdy, b.dzdy), "depth");
  check(sameBits(a.x0, b.x0) && sameBits(a.y0, b.y0), "x0y0");
  check(a.primitiveId == b.primitiveId, "primitiveId");
  check(a.frontFacing == b.frontFacing, "frontFacing");
  check(a.line == b.line, "line");
  check(a.small == b.small, "small");
  check(sameBits(a.lineEdge, b.lineEdge), "lineEdge");
  if (!barycentric) return d; // not made for a shader that reads no varyings
  check(sameBits(a.b1x, b.b1x) && sameBits(a.b1y, b.b1y) && sameBits(a.b2x, b.b2x) && sameBits(a.b2y, b.b2y),
        "barycentric");
  for (int k = 0; k < 3; ++k) check(sameBits(a.invW[k], b.invW[k]), "invW");
  return d;
}

ProjectedVertex vertexAt(float x, float y, float z, float invW) {
  return {{x, y, z, invW}, static_cast<std::int32_t>(snap(x)), static_cast<std::int32_t>(snap(y))};
}

// Setup of one triangle as GL-RULES.md states it, written out here. Returns false when it is
// culled, has zero area after snapping, or covers no pixel centre of the viewport (checked pixel
// by pixel when its bounds hold at most 4).
bool reference(const ProjectedVertex (&v)[3], const Viewport& vp, const DrawState& state, bool d32f, std::uint32_t id,
               SetupTriangle<1>& out) {
  std::int64_t X[3], Y[3];
  for (int k = 0; k < 3; ++k) X[k] = v[k].X, Y[k] = v[k].Y;
  const std::int64_t det = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
  if (det == 0) return false;
  const bool front = det > 0;
  if ((state.cull == CullMode::Back && !front) || (state.cull == CullMode::Front && front)) return false;
  // Pixel centres 256 (px, py) within the hull's bounds: ceil and floor of X / 256.
  auto ceilDiv = [](std::int64_t a) { return static_cast<int>(std::ceil(static_cast<double>(a) / 256.0)); };
  auto floorDiv = [](std::int64_t a) { return static_cast<int>(std::floor(static_cast<double>(a) / 256.0)); };
  const std::int64_t minX = std::min({X[0], X[1], X[2]}), maxX = std::max({X[0], X[1], X[2]});
  const std::int64_t minY = std::min({Y[0], Y[1], Y[2]}), maxY = std::max({Y[0], Y[1], Y[2]});
  out.minX = std::max(ceilDiv(minX), vp.x), out.maxX = std::min(floorDiv(maxX), vp.x + vp.width - 1);
  out.minY = std::max(ceilDiv(minY), vp.y), out.maxY = std::min(floorDiv(maxY), vp.y + vp.height - 1);
  if (out.minX > out.maxX || out.minY > out.maxY) return false;
  out.small = maxX - minX < kSmallExtent && maxY - minY < kSmallExtent;
  // Counter-clockwise order; an edge from i to j owns its pixels when it goes down (dy < 0) or is
  // horizontal going right: E = dx (Py - yi) - dy (Px - xi), minus 1 where it does not own them.
  const int o[3] = {0, front ? 1 : 2, front ? 2 : 1};
  for (int e = 0; e < 3; ++e) {
    const int i = o[e], j = o[(e + 1) % 3];
    const std::int64_t dx = X[j] - X[i], dy = Y[j] - Y[i];
    const bool owns = dy < 0 || (dy == 0 && dx > 0);
    out.edge[e] = {dy * X[i] - dx * Y[i] - (owns ? 0 : 1), -dy * 256, dx * 256};
  }
  out.lineEdge = {0, 0, 0};
  out.line = false;
  if ((out.maxX - out.minX + 1) * (out.maxY - out.minY + 1) <= 4) {
    bool any = false;
    for (int py = out.minY; py <= out.maxY; ++py)
      for (int px = out.minX; px <= out.maxX; ++px) {
        bool inside = true;
        for (const Edge& g : out.edge) inside = inside && g.c + g.stepX * px + g.stepY * py >= 0;
        any = any || inside;
      }
    if (!any) return false;
  }
  const float xw[3] = {v[0].w.x, v[1].w.x, v[2].w.x}, yw[3] = {v[0].w.y, v[1].w.y, v[2].w.y},
              zw[3] = {v[0].w.z, v[1].w.z, v[2].w.z};
  const double ex1 = double(xw[1]) - xw[0], ey1 = double(yw[1]) - yw[0];
  const double ex2 = double(xw[2]) - xw[0], ey2 = double(yw[2]) - yw[0];
  const double area = ex1 * ey2 - ex2 * ey1;
  if (!(std::abs(area) > 0.0) || !std::isfinite(area)) return false;
  out.x0 = xw[0], out.y0 = yw[0];
  out.b1x = static_cast<float>(ey2 / area), out.b1y = static_cast<float>(-ex2 / area);
  out.b2x = static_cast<float>(-ey1 / area), out.b2y = static_cast<float>(ex1 / area);
  const double dz1 = double(zw[1]) - zw[0], dz2 = double(zw[2]) - zw[0];
  out.dzdx = (dz1 * ey2 - dz2 * ey1) / area, out.dzdy = (dz2 * ex1 - dz1 * ex2) / area;
  for (int k = 0; k < 3; ++k) out.invW[k] = v[k].w.invW;
  out.z0 = zw[0] + polygonOffset(state, d32f, zw, out.dzdx, out.dzdy);
  out.primitiveId = id;
  out.frontFacing = front;
  return true;
}

// A random triangle of kind `kind` in a w x h viewport.
void randomTriangle(SplitMix64& rng, int kind, int w, int h, ProjectedVertex (&v)[3]) {
  const double cx = rng.uniform(-20, w + 20), cy = rng.uniform(-20, h + 20);
  for (int k = 0; k < 3; ++k) {
    double x = 0, y = 0;
    switch (kind) {
    case 0: // within a pixel or two, vertices on pixel centres or on 1/256 steps around them
      x = std::floor(cx) + 0.5 + std::round(rng.uniform(-2, 2)) + (rng.uniform() < 0.5 ? 0 : rng.uniform(-1, 1));
      y = std::floor(cy) + 0.5 + std::round(rng.uniform(-2, 2)) + (rng.uniform() < 0.5 ? 0 : rng.uniform(-1, 1));
      break;
    case 1: // a few pixels
      x = cx + rng.uniform(-4, 4), y = cy + rng.uniform(-4, 4);
      break;
    case 2: // thin: long in one direction, a fraction of a pixel across
      x = cx + (k == 1 ? rng.uniform(-80, 80) : rng.uniform(-0.3, 0.3)), y = cy + rng.uniform(-0.3, 0.3);
      break;
    case 3: // large, out to the guard band (setup.hpp's budget: |x|, |y| < 2^14)
      x = rng.uniform(-12000, 12000), y = rng.uniform(-12000, 12000);
      break;
    default: // degenerate: a repeated vertex or three on a line
      x = k == 2 ? cx + 3 : cx + k * 1.5, y = k == 2 ? cy + 3 : cy + k * 1.5;
    }
    v[k] = vertexAt(static_cast<float>(x), static_cast<float>(y), static_cast<float>(rng.uniform()),
                    static_cast<float>(rng.uniform(0.1, 4)));
  }
  if (kind == 4 && rng.uniform() < 0.5) v[1] = v[0];
}

} // namespace

TEST_CASE("Setup at widths 4 and 1 accepts the triangles GL-RULES.md's setup accepts, with records the same "
          "to the bit, for every kind of triangle, cull mode and polygon offset") {
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
    WARN("no AVX2 and FMA here: setup's AVX2 build does not run on this CPU, nothing to compare");
    return;
  }
  const int w = 300, h = 200;
  const Viewport vp{0, 0, w, h};
  SplitMix64 rng{20261221};
  std::size_t accepted = 0, rejected = 0, tinyAccepted = 0, tinyRejected = 0;
  for (const CullMode cull : {CullMode::None, CullMode::Back, CullMode::Front})
    for (int offset = 0; offset < 3; ++offset) {
      DrawState state;
      state.cull = cull;
      if (offset > 0) state.offsetFactor = 3.0F, state.offsetUnits = 1.0F;
      const bool d32f = offset == 2;
      for (int group = 0; group < 4000; ++group) {
        ProjectedVertex tri[4][3];
        const ProjectedVertex* v[4][3];
        std::uint32_t ids[4];
        const int count = 1 + group % 4;
        for (int l = 0; l < 4; ++l) {
          randomTriangle(rng, static_cast<int>(rng.next() % 5), w, h, tri[l]);
          for (int k = 0; k < 3; ++k) v[l][k] = &tri[l][k];
          ids[l] = static_cast<std::uint32_t>(4 * group + l);
        }
        SetupTriangle<1> wide[4], depthOnly[4];
        const unsigned mask = four<true>(v, count, vp, state, d32f, ids, wide);
        REQUIRE(four<false>(v, count, vp, state, d32f, ids, depthOnly) == mask);
        int written = 0;
        for (int l = 0; l < 4; ++l) {
          SetupTriangle<1> expected, single, singleDepthOnly;
          expected.minX = 1, expected.maxX = 0; // bounds left empty unless setup gets as far as making them
          const bool accept = l < count && reference(tri[l], vp, state, d32f, ids[l], expected);
          INFO("group " << group << " lane " << l << " of " << count);
          REQUIRE(((mask >> l) & 1u) == (accept ? 1u : 0u));
          if (l < count) {
            REQUIRE(one<true>(tri[l], vp, state, d32f, ids[l], single) == accept);
            REQUIRE(one<false>(tri[l], vp, state, d32f, ids[l], singleDepthOnly) == accept);
          }
          const bool tiny = expected.minX <= expected.maxX && expected.minY <= expected.maxY &&
                            (expected.maxX - expected.minX + 1) * (expected.maxY - expected.minY + 1) <= 4;
          if (l < count) (accept ? accepted : rejected) += 1;
          if (l < count && tiny) (accept ? tinyAccepted : tinyRejected) += 1;
          if (accept) {
            REQUIRE(differences(single, expected).empty());
            REQUIRE(differences(singleDepthOnly, expected, false).empty());
            REQUIRE(differences(depthOnly[written], expected, false).empty());
            REQUIRE(differences(wide[written++], expected).empty());
          }
        }
      }
    }
  // Every branch of setup was taken: both outcomes, and both for bounds of at most 4 pixels.
  CHECK(accepted > 1000);
  CHECK(rejected > 1000);
  CHECK(tinyAccepted > 100);
  CHECK(tinyRejected > 100);
}
#endif
