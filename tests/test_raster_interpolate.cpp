// Pass 2's interpolation (visibility.hpp's `interpolate`, written once over the lane type) at every
// width, 1 and 8 (the baseline build's and the AVX2 build's lanes, lanes.hpp), compiled here for
// AVX2 as the CPU backend's second build is (isa.hpp), against the formulas of GL-RULES.md written
// out lane by lane in this file (rasterize.hpp's quad lane: window-space barycentrics from the
// float planes, perspective-correct weights, v0 + w1 d1 + w2 d2; depth in double): for random
// triangles under perspective and random pixels in and around them, every built-in, every varying
// and every derivative of every lane has those bits. Varying counts 3, 6 and 12 take the partial
// loads of a partial vector, one whole vector and a vector and a part; derivatives from varying 0
// and from varying 2 (a shader that forms them for some varyings only).

#include "nprt/core/random.hpp"
#include "nprt/raster/framebuffer.hpp"
#include "nprt/raster/state.hpp"

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define NPRT_BUILD_AVX2 1
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#include "nprt/raster/visibility.hpp"
namespace {
using nprt::raster::FragmentLanes, nprt::raster::SetupTriangle, nprt::raster::VaryingPlanes;
// Both widths with derivatives from varying kFrom, compiled for AVX2 (a baseline function cannot
// inline them).
template <int N, int kFrom> void wide(const SetupTriangle<N>* const (&t)[8], const VaryingPlanes<N>* const (&v)[8],
                                      const int (&px)[8], const int (&py)[8], FragmentLanes<N, 8>& q) {
  nprt::raster::detail::interpolate8<true, kFrom, true>(t, v, px, py, q);
}
template <int N, int kFrom>
void lane(const SetupTriangle<N>& t, const VaryingPlanes<N>& v, int px, int py, FragmentLanes<N, 8>& q, int l) {
  nprt::raster::detail::interpolateLane<true, kFrom, true>(t, v, px, py, q, l);
}
template <int N> bool setUp(const nprt::raster::ClipVertex<N> (&v)[3], const nprt::raster::Viewport& vp,
                            std::uint32_t id, SetupTriangle<N>& out, VaryingPlanes<N>& planes) {
  return nprt::raster::setupTriangle(v[0], v[1], v[2], vp, nprt::raster::DrawState{}, false, id, out, planes);
}
} // namespace
#pragma GCC pop_options
#define NPRT_TEST_WIDE_INTERPOLATION 1
#endif

#if defined(NPRT_TEST_WIDE_INTERPOLATION)
using namespace nprt;
using namespace nprt::raster;

namespace {

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// The perspective-correct weights (w1, w2) of t at pixel (px, py): GL-RULES.md's order.
template <int N> glm::vec2 weights(const SetupTriangle<N>& t, int px, int py) {
  const float fx = static_cast<float>(px) + 0.5F, fy = static_cast<float>(py) + 0.5F;
  const float dx = fx - t.x0, dy = fy - t.y0;
  const float l1 = t.b1x * dx + t.b1y * dy, l2 = t.b2x * dx + t.b2y * dy;
  const float l0 = 1.0F - l1 - l2;
  const float p0 = l0 * t.invW[0], p1 = l1 * t.invW[1], p2 = l2 * t.invW[2];
  const float inv = 1.0F / (p0 + p1 + p2);
  return {p1 * inv, p2 * inv};
}
template <int N> float varyingAt(const VaryingPlanes<N>& v, glm::vec2 w, int k) {
  return v.v0[k] + w[0] * v.d1[k] + w[1] * v.d2[k];
}

/// Lane l of q against the formulas, for a shader with derivatives from varying kFrom.
template <int N, int kFrom> void requireExpected(const SetupTriangle<N>& t, const VaryingPlanes<N>& v, int px, int py,
                                                 const FragmentLanes<N, 8>& q, int l) {
  const float fx = static_cast<float>(px) + 0.5F, fy = static_cast<float>(py) + 0.5F;
  REQUIRE(sameBits(q.fragCoordX[l], fx));
  REQUIRE(sameBits(q.fragCoordY[l], fy));
  const double z = t.z0 + t.dzdx * (double(fx) - t.x0) + t.dzdy * (double(fy) - t.y0);
  REQUIRE(sameBits(q.fragDepth[l], static_cast<float>(z)));
  REQUIRE(q.primitiveId[l] == t.primitiveId);
  REQUIRE(q.frontFacing[l] == t.frontFacing);
  const glm::vec2 w = weights(t, px, py), wx = weights(t, px ^ 1, py), wy = weights(t, px, py ^ 1);
  for (int k = 0; k < N; ++k) {
    INFO("varying " << k);
    const float here = varyingAt(v, w, k);
    REQUIRE(sameBits(q.varying[k][l], here));
    if (k < kFrom) continue;
    const float vx = varyingAt(v, wx, k), vy = varyingAt(v, wy, k);
    REQUIRE(sameBits(q.dVdx[k][l], (px & 1) == 0 ? vx - here : here - vx));
    REQUIRE(sameBits(q.dVdy[k][l], (py & 1) == 0 ? vy - here : here - vy));
  }
}

template <int N, int kFrom> void compareInterpolations(std::uint64_t seed) {
  const Viewport vp{0, 0, 300, 200};
  SplitMix64 rng{seed};
  // Random triangles in clip space (w from 0.2 to 5: strong perspective), some a pixel or two
  // across, some large; varyings of mixed magnitudes.
  std::vector<SetupTriangle<N>> tris;
  std::vector<VaryingPlanes<N>> made; // setup's planes, beside the records as a chunk keeps them (draw.hpp)
  while (tris.size() < 400) {
    ClipVertex<N> v[3];
    const bool tiny = tris.size() % 2 == 0;
    const double cx = rng.uniform(-1, 1), cy = rng.uniform(-1, 1);
    for (ClipVertex<N>& c : v) {
      const double w = rng.uniform(0.2, 5), r = tiny ? 0.01 : 0.8;
      c.position = glm::vec4(static_cast<float>((cx + rng.uniform(-r, r)) * w),
                             static_cast<float>((cy + rng.uniform(-r, r)) * w), static_cast<float>(rng.uniform(-w, w)),
                             static_cast<float>(w));
      for (float& f : c.varying) f = static_cast<float>(rng.uniform(-1, 1) * std::pow(10.0, rng.uniform(-3, 3)));
    }
    SetupTriangle<N> s;
    VaryingPlanes<N> planes;
    if (setUp(v, vp, static_cast<std::uint32_t>(tris.size()), s, planes)) tris.push_back(s), made.push_back(planes);
  }
  // The planes also from an array of their own, as a deferred primitive's (the last one at the end
  // of the allocation: a masked load must not read past it).
  std::vector<VaryingPlanes<N>> planes(tris.size());
  for (std::size_t i = 0; i < tris.size(); ++i) planes[i] = made[i];
  for (int group = 0; group < 4000; ++group) {
    const SetupTriangle<N>* t[8];
    const VaryingPlanes<N>* p[8];
    int px[8], py[8];
    // Runs of lanes on one primitive, as a row of a tile gives them.
    std::size_t k = rng.next() % tris.size();
    for (int l = 0; l < 8; ++l) {
      if (rng.uniform() < 0.4) k = l == 0 && group % 3 == 0 ? tris.size() - 1 : rng.next() % tris.size();
      t[l] = &tris[k];
      p[l] = group % 2 ? &planes[k] : &made[k];
      px[l] = std::clamp(t[l]->minX + static_cast<int>(rng.next() % 5) - 1, 0, vp.width - 1);
      py[l] = std::clamp(t[l]->minY + static_cast<int>(rng.next() % 5) - 1, 0, vp.height - 1);
    }
    FragmentLanes<N, 8> a{}, b{};
    wide<N, kFrom>(t, p, px, py, a);
    for (int l = 0; l < 8; ++l) lane<N, kFrom>(*t[l], *p[l], px[l], py[l], b, l);
    INFO("group " << group);
    for (int l = 0; l < 8; ++l) {
      INFO("lane " << l);
      {
        INFO("width 8");
        requireExpected<N, kFrom>(*t[l], *p[l], px[l], py[l], a, l);
      }
      INFO("width 1");
      requireExpected<N, kFrom>(*t[l], *p[l], px[l], py[l], b, l);
    }
  }
}

} // namespace

TEST_CASE("Interpolation at every lane width: the formulas' bits in every lane") {
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
    WARN("no AVX2 and FMA here: the AVX2 build's interpolation does not run on this CPU, nothing to compare");
    return;
  }
  compareInterpolations<3, 0>(3);
  compareInterpolations<6, 2>(6);
  compareInterpolations<12, 0>(12);
  compareInterpolations<12, 2>(13);
}
#endif
