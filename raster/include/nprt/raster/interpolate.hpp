#pragma once
// Interpolation of a primitive's built-ins and varyings at pixel centres (GL 4.6 section 14.6.1,
// eq. 14.9 for perspective correction), written once over the lane type (lanes.hpp): pass 2 of
// the visibility buffer eight pixels at a time (visibility.hpp), the quad path one lane at a time
// (rasterize.hpp).

#include "nprt/raster/isa.hpp"
#include "nprt/raster/lanes.hpp"
#include "nprt/raster/setup.hpp"
#include "nprt/raster/shader.hpp"

#include <cstddef>
#include <type_traits>

namespace nprt::raster {
inline namespace NPRT_ISA {
namespace detail {

/// Interpolation, written once over the lane type L (lanes.hpp), W = L::kWidth lanes at
/// a time: lane l of q (from `base`) gets the built-ins and (kVaryings) the interpolants of
/// primitive t[l] with planes v[l] at pixel (px[l], py[l]), and for a shader with derivatives also
/// those at the pixel's quad neighbours in x and in y, and their differences (shader.hpp), by the
/// operations rasterize.hpp performs for a quad lane, in its order. The records' fields come in by
/// rows (a transpose: z0, dzdx, dzdy, (x0, y0); b1x, b1y, b2x, b2y, invW[3]); a lane's varyings are
/// computed side by side, up to W a vector, then transposed into q's [varying][lane] order.
template <class L, bool kDerivatives, int kFrom, bool kVaryings, int N, int Q>
[[gnu::always_inline]] inline void interpolate(const SetupTriangle<N>* const (&t)[L::kWidth],
                                               const VaryingPlanes<N>* const (&v)[L::kWidth], const int* px,
                                               const int* py, FragmentLanes<N, Q>& q, int base) {
  using F = typename L::Float;
  using D = typename L::Double;
  constexpr int W = L::kWidth;
  using S = SetupTriangle<N>;
  static_assert(offsetof(S, dzdx) == offsetof(S, z0) + 8 && offsetof(S, dzdy) == offsetof(S, z0) + 16 &&
                offsetof(S, x0) == offsetof(S, z0) + 24 && offsetof(S, y0) == offsetof(S, z0) + 28);
  static_assert(offsetof(S, b1y) == offsetof(S, b1x) + 4 && offsetof(S, b2x) == offsetof(S, b1x) + 8 &&
                offsetof(S, b2y) == offsetof(S, b1x) + 12 && offsetof(S, invW) == offsetof(S, b1x) + 16 &&
                offsetof(S, b1x) + 32 <= sizeof(S)); // a row of eight floats stays in the record
  const F fx = L::fromInts(px) + F(0.5F), fy = L::fromInts(py) + F(0.5F);
  L::store(q.fragCoordX + base, fx);
  L::store(q.fragCoordY + base, fy);
  D depth[3];
  F x0, y0;
  L::rowsThenPair([&](int l) { return &t[l]->z0; }, depth, x0, y0);
  // (z0 + dzdx (fx - x0)) + dzdy (fy - y0) in double, rounded to float.
  const D z = (depth[0] + depth[1] * (L::widen(fx) - L::widen(x0))) + depth[2] * (L::widen(fy) - L::widen(y0));
  L::store(q.fragDepth + base, L::narrow(z));
  for (int l = 0; l < W; ++l) q.primitiveId[base + l] = t[l]->primitiveId, q.frontFacing[base + l] = t[l]->frontFacing;
  if constexpr (kVaryings) { // else the shader reads none (shader.hpp, readsVaryings)
    F b[7];
    L::rows([&](int l) { return &t[l]->b1x; }, b);
    // The perspective-correct weights (w1, w2) at window position (x, y).
    auto weights = [&](F x, F y, F& w1, F& w2) {
      const F dx = x - x0, dy = y - y0;
      const F l1 = b[0] * dx + b[1] * dy, l2 = b[2] * dx + b[3] * dy;
      const F l0 = F(1.0F) - l1 - l2;
      const F p0 = l0 * b[4], p1 = l1 * b[5], p2 = l2 * b[6];
      const F inv = F(1.0F) / (p0 + p1 + p2);
      w1 = p1 * inv, w2 = p2 * inv;
    };
    // v0 + w1 d1 + w2 d2 of varyings kFirst .. N - 1 into out[k] + base (kFirst a constant: with
    // a variable first varying, GCC copied the last chunk through the stack piece by piece).
    auto varyings = [&]<int kFirst>(std::integral_constant<int, kFirst>, F w1, F w2, float(*out)[Q]) {
      alignas(32) float a[W], c[W];
      L::store(a, w1);
      L::store(c, w2);
      for (int k0 = kFirst; k0 < N; k0 += W) {
        const int count = N - k0 < W ? N - k0 : W;
        F r[W];
        for (int l = 0; l < W; ++l) {
          const VaryingPlanes<N>& p = *v[l];
          r[l] = (L::loadPart(p.v0 + k0, count) + F(a[l]) * L::loadPart(p.d1 + k0, count)) +
                 F(c[l]) * L::loadPart(p.d2 + k0, count);
        }
        L::transposeRows(r);
        for (int k = 0; k < count; ++k) L::store(out[k0 + k] + base, r[k]);
      }
    };
    F w1, w2;
    weights(fx, fy, w1, w2);
    varyings(std::integral_constant<int, 0>{}, w1, w2, q.varying);
    if constexpr (kDerivatives) {
      // The neighbours px ^ 1 and py ^ 1 (window centres x + 1 or x - 1 as px is even or odd).
      int nx[W], ny[W];
      for (int l = 0; l < W; ++l) nx[l] = px[l] ^ 1, ny[l] = py[l] ^ 1;
      const F gx = L::fromInts(nx) + F(0.5F), gy = L::fromInts(ny) + F(0.5F);
      F wx1, wx2, wy1, wy2;
      weights(gx, fy, wx1, wx2);
      weights(fx, gy, wy1, wy2);
      float vx[N > 0 ? N : 1][Q], vy[N > 0 ? N : 1][Q];
      varyings(std::integral_constant<int, kFrom>{}, wx1, wx2, vx);
      varyings(std::integral_constant<int, kFrom>{}, wy1, wy2, vy);
      // Differences taken right minus left and bottom minus top: the quad's derivatives.
      const auto left = fx < gx, top = fy < gy;
      for (int k = kFrom; k < N; ++k) {
        const F here = L::load(q.varying[k] + base), x = L::load(vx[k] + base), y = L::load(vy[k] + base);
        L::store(q.dVdx[k] + base, L::select(here - x, x - here, left));
        L::store(q.dVdy[k] + base, L::select(here - y, y - here, top));
      }
    }
  }
}

#if defined(NPRT_BUILD_AVX2)
/// Eight lanes, kept out of line: inlined into the tile function, it ran slower (three-tone's
/// pass 2 by a quarter).
template <bool kDerivatives, int kFrom, bool kVaryings, int N>
[[gnu::noinline]] void interpolate8(const SetupTriangle<N>* const (&t)[8], const VaryingPlanes<N>* const (&v)[8],
                                    const int (&px)[8], const int (&py)[8], FragmentLanes<N, 8>& q) {
  interpolate<Lanes<8>, kDerivatives, kFrom, kVaryings>(t, v, px, py, q, 0);
}
#endif

/// One lane, lane l of q.
template <bool kDerivatives, int kFrom, bool kVaryings, int N, int Q> [[gnu::always_inline]] inline void
interpolateLane(const SetupTriangle<N>& t, const VaryingPlanes<N>& v, int px, int py, FragmentLanes<N, Q>& q, int l) {
  const SetupTriangle<N>* const tl[1] = {&t};
  const VaryingPlanes<N>* const vl[1] = {&v};
  interpolate<Lanes<1>, kDerivatives, kFrom, kVaryings>(tl, vl, &px, &py, q, l);
}

} // namespace detail
} // namespace NPRT_ISA
} // namespace nprt::raster
