#pragma once
// Triangle setup four triangles at a time (AVX2 build only): setupTriangleCoverage (setup.hpp) on
// four lanes, the same integer and IEEE operations in the same order, so the same records and the
// same rejections, without the branches that a triangle's orientation, bounds and culling cost
// one at a time (the horse's triangles face either way at random: a mispredicted branch each).
//
// What makes it exact:
//  - the snapped coordinates are below 2^22 and their differences below 2^23 (setup.hpp), so
//    det, the edge constants and the edge functions at the pixels of a small bound are int64
//    products of int32 values: _mm256_mul_epi32, exact;
//  - the barycentric and depth planes are the scalar code's double operations one by one
//    (no contraction into FMA: these are intrinsics), rounded to float by cvtpd2ps as
//    static_cast<float> rounds (nearest even);
//  - the polygon offset, rare and with a frexp for D32F, is polygonOffset() itself, per lane.

#include "nprt/raster/isa.hpp"
#include "nprt/raster/setup.hpp"

#if defined(NPRT_BUILD_AVX2)
#include <immintrin.h>

#include <cstddef>
#include <cstdint>

namespace nprt::raster {
inline namespace NPRT_ISA {

namespace detail {
// Helpers as functions, not lambdas: a lambda's AVX arguments and results would not take the
// translation unit's AVX2 target (GCC's -Wpsabi).
[[gnu::always_inline]] inline __m256i wide64(__m128i a) { return _mm256_cvtepi32_epi64(a); }
[[gnu::always_inline]] inline unsigned signBits(__m256i m) {
  return static_cast<unsigned>(_mm256_movemask_pd(_mm256_castsi256_pd(m)));
}
[[gnu::always_inline]] inline unsigned signBits(__m128i m) {
  return static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(m)));
}
[[gnu::always_inline]] inline __m128i select(__m128i m, int a, __m128i b) {
  return _mm_blendv_epi8(b, _mm_set1_epi32(a), m);
}
/// Four vectors of four 64-bit lanes, transposed: out[l] holds lane l of a, b, c, d in that order.
[[gnu::always_inline]] inline void transpose64(__m256i a, __m256i b, __m256i c, __m256i d, __m256i (&out)[4]) {
  const __m256i ab0 = _mm256_unpacklo_epi64(a, b), ab1 = _mm256_unpackhi_epi64(a, b); // lanes 0, 2 and 1, 3
  const __m256i cd0 = _mm256_unpacklo_epi64(c, d), cd1 = _mm256_unpackhi_epi64(c, d);
  out[0] = _mm256_permute2x128_si256(ab0, cd0, 0x20), out[1] = _mm256_permute2x128_si256(ab1, cd1, 0x20);
  out[2] = _mm256_permute2x128_si256(ab0, cd0, 0x31), out[3] = _mm256_permute2x128_si256(ab1, cd1, 0x31);
}
/// The same for four vectors of four 32-bit lanes.
[[gnu::always_inline]] inline void transpose32(__m128 a, __m128 b, __m128 c, __m128 d, __m128 (&out)[4]) {
  _MM_TRANSPOSE4_PS(a, b, c, d);
  out[0] = a, out[1] = b, out[2] = c, out[3] = d;
}
} // namespace detail

/// Sets up triangles v[l] (lanes l < count; lanes past it are never accepted), each from vertices
/// already inside the clip volume, as setupTriangleCoverage would. Returns the mask of the lanes it
/// accepts; their records go to out[0], out[1], ... in lane order (`deferred` and `vertex` left to
/// the caller). Without kBarycentric, the interpolation's fields (b1x .. b2y, invW) are not made:
/// for a shader that reads no varyings (shader.hpp, readsVaryings), which never reads them.
template <bool kBarycentric = true, int N> [[gnu::always_inline]] inline unsigned
setupTrianglesCoverage4(const ProjectedVertex* const (&v)[4][3], int count, const Viewport& vp, const DrawState& state,
                        bool d32f, const std::uint32_t (&primitiveId)[4], SetupTriangle<N>* out) {
  // Vertex k of the four lanes: window x, y, z, 1/w as float lanes, snapped X, Y as int32 lanes.
  __m128 xw[3], yw[3], zw[3], iw[3];
  __m128i X[3], Y[3];
  for (int k = 0; k < 3; ++k) {
    __m128 r0 = _mm_loadu_ps(&v[0][k]->w.x), r1 = _mm_loadu_ps(&v[1][k]->w.x);
    __m128 r2 = _mm_loadu_ps(&v[2][k]->w.x), r3 = _mm_loadu_ps(&v[3][k]->w.x);
    _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
    xw[k] = r0, yw[k] = r1, zw[k] = r2, iw[k] = r3;
    const __m128i q01 = _mm_unpacklo_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(&v[0][k]->X)),
                                           _mm_loadl_epi64(reinterpret_cast<const __m128i*>(&v[1][k]->X)));
    const __m128i q23 = _mm_unpacklo_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(&v[2][k]->X)),
                                           _mm_loadl_epi64(reinterpret_cast<const __m128i*>(&v[3][k]->X)));
    X[k] = _mm_unpacklo_epi64(q01, q23), Y[k] = _mm_unpackhi_epi64(q01, q23);
  }
  using detail::select, detail::signBits, detail::wide64;
  const __m256i zero = _mm256_setzero_si256();
  unsigned accept = (1u << count) - 1u;

  // Orientation and culling: det of the snapped vertices, exact in int64.
  const __m256i det =
      _mm256_sub_epi64(_mm256_mul_epi32(wide64(_mm_sub_epi32(X[1], X[0])), wide64(_mm_sub_epi32(Y[2], Y[0]))),
                       _mm256_mul_epi32(wide64(_mm_sub_epi32(X[2], X[0])), wide64(_mm_sub_epi32(Y[1], Y[0]))));
  const __m256i front = _mm256_cmpgt_epi64(det, zero);
  const unsigned frontBits = signBits(front);
  accept &= ~signBits(_mm256_cmpeq_epi64(det, zero));
  if (state.cull == CullMode::Back) accept &= frontBits;
  if (state.cull == CullMode::Front) accept &= ~frontBits;

  // Pixel bounds (pixelBounds): int32 lanes, as the values fit.
  const __m128i minX = _mm_min_epi32(X[0], _mm_min_epi32(X[1], X[2])),
                maxX = _mm_max_epi32(X[0], _mm_max_epi32(X[1], X[2]));
  const __m128i minY = _mm_min_epi32(Y[0], _mm_min_epi32(Y[1], Y[2])),
                maxY = _mm_max_epi32(Y[0], _mm_max_epi32(Y[1], Y[2]));
  const __m128i zero4 = _mm_setzero_si128();
  const __m128i minPX = _mm_max_epi32(_mm_sub_epi32(zero4, _mm_srai_epi32(_mm_sub_epi32(zero4, minX), kSubpixelBits)),
                                      _mm_set1_epi32(vp.x));
  const __m128i maxPX = _mm_min_epi32(_mm_srai_epi32(maxX, kSubpixelBits), _mm_set1_epi32(vp.x + vp.width - 1));
  const __m128i minPY = _mm_max_epi32(_mm_sub_epi32(zero4, _mm_srai_epi32(_mm_sub_epi32(zero4, minY), kSubpixelBits)),
                                      _mm_set1_epi32(vp.y));
  const __m128i maxPY = _mm_min_epi32(_mm_srai_epi32(maxY, kSubpixelBits), _mm_set1_epi32(vp.y + vp.height - 1));
  accept &= ~signBits(_mm_or_si128(_mm_cmpgt_epi32(minPX, maxPX), _mm_cmpgt_epi32(minPY, maxPY)));
  const __m128i extent = _mm_set1_epi32(static_cast<std::int32_t>(kSmallExtent));
  const unsigned smallBits = signBits(_mm_and_si128(_mm_cmpgt_epi32(extent, _mm_sub_epi32(maxX, minX)),
                                                    _mm_cmpgt_epi32(extent, _mm_sub_epi32(maxY, minY))));

  // Edges of the counter-clockwise order (0, 1, 2) or (0, 2, 1), as makeEdge makes them.
  const __m256i xa = wide64(X[0]), ya = wide64(Y[0]);
  const __m256i xb = _mm256_blendv_epi8(wide64(X[2]), wide64(X[1]), front),
                yb = _mm256_blendv_epi8(wide64(Y[2]), wide64(Y[1]), front);
  const __m256i xc = _mm256_blendv_epi8(wide64(X[1]), wide64(X[2]), front),
                yc = _mm256_blendv_epi8(wide64(Y[1]), wide64(Y[2]), front);
  const __m256i ex[3] = {xa, xb, xc}, ey[3] = {ya, yb, yc};
  __m256i ec[3], esx[3], esy[3];
  for (int e = 0; e < 3; ++e) { // from vertex e to vertex e + 1
    const __m256i xi = ex[e], yi = ey[e], dx = _mm256_sub_epi64(ex[(e + 1) % 3], xi),
                  dy = _mm256_sub_epi64(ey[(e + 1) % 3], yi);
    const __m256i owns = _mm256_or_si256(_mm256_cmpgt_epi64(zero, dy),
                                         _mm256_and_si256(_mm256_cmpeq_epi64(dy, zero), _mm256_cmpgt_epi64(dx, zero)));
    const __m256i c = _mm256_sub_epi64(_mm256_mul_epi32(dy, xi), _mm256_mul_epi32(dx, yi));
    ec[e] = _mm256_add_epi64(c, _mm256_andnot_si256(owns, _mm256_set1_epi64x(-1))); // - 1 unless it owns
    esx[e] = _mm256_slli_epi64(_mm256_sub_epi64(zero, dy), kSubpixelBits);
    esy[e] = _mm256_slli_epi64(dx, kSubpixelBits);
  }

  // Bounds of at most 4 pixel centres and none covered: rejected. Centre j of a bound w pixels
  // wide is (j mod w, j div w) from its corner, for j below w h. Tested for every group of four,
  // with or without such a lane: which groups have one follows no pattern, and the branch,
  // mispredicted, cost more than the test (measured on the horse).
  const __m128i w = _mm_add_epi32(_mm_sub_epi32(maxPX, minPX), _mm_set1_epi32(1));
  const __m128i cells = _mm_mullo_epi32(w, _mm_add_epi32(_mm_sub_epi32(maxPY, minPY), _mm_set1_epi32(1)));
  const unsigned tinyBits = signBits(_mm_cmpgt_epi32(_mm_set1_epi32(5), cells)) & accept;
  {
    const __m128i one = _mm_set1_epi32(1), w1 = _mm_cmpeq_epi32(w, one), w2 = _mm_cmpeq_epi32(w, _mm_set1_epi32(2));
    const __m128i ox[4] = {zero4, select(w1, 0, one), select(w1, 0, select(w2, 0, _mm_set1_epi32(2))),
                           select(w1, 0, select(w2, 1, _mm_set1_epi32(3)))};
    const __m128i oy[4] = {zero4, select(w1, 1, zero4), select(w1, 2, select(w2, 1, zero4)),
                           select(w1, 3, select(w2, 1, zero4))};
    unsigned covered = 0;
    for (int j = 0; j < 4; ++j) {
      const __m256i px = wide64(_mm_add_epi32(minPX, ox[j])), py = wide64(_mm_add_epi32(minPY, oy[j]));
      __m256i any = zero;
      for (int e = 0; e < 3; ++e)
        any = _mm256_or_si256(
            any, _mm256_add_epi64(_mm256_add_epi64(ec[e], _mm256_mul_epi32(esx[e], px)), _mm256_mul_epi32(esy[e], py)));
      covered |= ~signBits(any) & signBits(_mm_cmpgt_epi32(cells, _mm_set1_epi32(j)));
    }
    accept &= ~(tinyBits & ~covered);
  }

  // Barycentric and depth planes from the float positions, in the original vertex order, in double.
  const __m256d x0 = _mm256_cvtps_pd(xw[0]), y0 = _mm256_cvtps_pd(yw[0]), z0 = _mm256_cvtps_pd(zw[0]);
  const __m256d ex1 = _mm256_sub_pd(_mm256_cvtps_pd(xw[1]), x0), ey1 = _mm256_sub_pd(_mm256_cvtps_pd(yw[1]), y0);
  const __m256d ex2 = _mm256_sub_pd(_mm256_cvtps_pd(xw[2]), x0), ey2 = _mm256_sub_pd(_mm256_cvtps_pd(yw[2]), y0);
  const __m256d area = _mm256_sub_pd(_mm256_mul_pd(ex1, ey2), _mm256_mul_pd(ex2, ey1));
  const __m256d sign = _mm256_set1_pd(-0.0), absArea = _mm256_andnot_pd(sign, area);
  accept &= static_cast<unsigned>(
      _mm256_movemask_pd(_mm256_and_pd(_mm256_cmp_pd(absArea, _mm256_setzero_pd(), _CMP_GT_OQ),
                                       _mm256_cmp_pd(absArea, _mm256_set1_pd(HUGE_VAL), _CMP_LT_OQ))));
  if (!accept) return 0;
  alignas(16) float b1x[4], b1y[4], b2x[4], b2y[4];
  if constexpr (kBarycentric) {
    _mm_store_ps(b1x, _mm256_cvtpd_ps(_mm256_div_pd(ey2, area)));
    _mm_store_ps(b1y, _mm256_cvtpd_ps(_mm256_div_pd(_mm256_xor_pd(ex2, sign), area)));
    _mm_store_ps(b2x, _mm256_cvtpd_ps(_mm256_div_pd(_mm256_xor_pd(ey1, sign), area)));
    _mm_store_ps(b2y, _mm256_cvtpd_ps(_mm256_div_pd(ex1, area)));
  }
  const __m256d dz1 = _mm256_sub_pd(_mm256_cvtps_pd(zw[1]), z0), dz2 = _mm256_sub_pd(_mm256_cvtps_pd(zw[2]), z0);
  alignas(32) double dzdx[4], dzdy[4];
  _mm256_store_pd(dzdx, _mm256_div_pd(_mm256_sub_pd(_mm256_mul_pd(dz1, ey2), _mm256_mul_pd(dz2, ey1)), area));
  _mm256_store_pd(dzdy, _mm256_div_pd(_mm256_sub_pd(_mm256_mul_pd(dz2, ex1), _mm256_mul_pd(dz1, ex2)), area));

  // The accepted lanes' records, field runs by the vector: each run's four lanes transposed into
  // one vector per record (the layout asserted below), rather than some thirty scalar fields a
  // record, each a load and a store (a tenth of setup's time on the horse, measured).
  static_assert(offsetof(SetupTriangle<N>, edge) == 0 && sizeof(Edge) == 24 && offsetof(SetupTriangle<N>, minX) == 72 &&
                offsetof(SetupTriangle<N>, minY) == 76 && offsetof(SetupTriangle<N>, maxX) == 80 &&
                offsetof(SetupTriangle<N>, maxY) == 84 && offsetof(SetupTriangle<N>, z0) == 88 &&
                offsetof(SetupTriangle<N>, dzdx) == 96 && offsetof(SetupTriangle<N>, dzdy) == 104 &&
                offsetof(SetupTriangle<N>, x0) == 112 && offsetof(SetupTriangle<N>, y0) == 116 &&
                offsetof(SetupTriangle<N>, lineEdge) == 128 && offsetof(SetupTriangle<N>, b1x) == 152 &&
                offsetof(SetupTriangle<N>, b1y) == 156 && offsetof(SetupTriangle<N>, b2x) == 160 &&
                offsetof(SetupTriangle<N>, b2y) == 164 && offsetof(SetupTriangle<N>, invW) == 168 &&
                offsetof(SetupTriangle<N>, vertex) == 180);
  // Bytes 0-64: edge 0, edge 1's constant; edge 1's steps, edge 2's constant and x step.
  __m256i edgesA[4], edgesB[4];
  detail::transpose64(ec[0], esx[0], esy[0], ec[1], edgesA);
  detail::transpose64(esx[1], esy[1], ec[2], esx[2], edgesB);
  alignas(32) std::int64_t sy2[4];
  _mm256_store_si256(reinterpret_cast<__m256i*>(sy2), esy[2]);
  // Bytes 72-88: the bounds.
  __m128 bounds[4];
  detail::transpose32(_mm_castsi128_ps(minPX), _mm_castsi128_ps(minPY), _mm_castsi128_ps(maxPX),
                      _mm_castsi128_ps(maxPY), bounds);
  // Bytes 88-120: z0 (plus the polygon offset, per lane as polygonOffset() makes it: x + 0.0 as the
  // scalar code adds it), dz/dx, dz/dy, then x0 and y0 as one 64-bit lane.
  __m256d z0v = _mm256_add_pd(z0, _mm256_setzero_pd());
  if (state.offsetFactor != 0.0F || state.offsetUnits != 0.0F) {
    alignas(16) float vz[3][4];
    for (int k = 0; k < 3; ++k) _mm_store_ps(vz[k], zw[k]);
    alignas(32) double z0s[4];
    for (int l = 0; l < 4; ++l) {
      const float z[3] = {vz[0][l], vz[1][l], vz[2][l]};
      z0s[l] = z[0] + polygonOffset(state, d32f, z, dzdx[l], dzdy[l]);
    }
    z0v = _mm256_load_pd(z0s);
  }
  const __m256i xy = _mm256_castps_si256(
      _mm256_set_m128(_mm_unpackhi_ps(xw[0], yw[0]), _mm_unpacklo_ps(xw[0], yw[0]))); // (x0, y0) of each lane
  __m256i depthPlane[4];
  detail::transpose64(_mm256_castpd_si256(z0v), _mm256_castpd_si256(_mm256_load_pd(dzdx)),
                      _mm256_castpd_si256(_mm256_load_pd(dzdy)), xy, depthPlane);
  // Bytes 152-184: b1x .. b2y, 1/w of the three vertices and a fourth lane that `vertex`, the
  // caller's, writes over.
  __m128 bary[4], invW[4];
  if constexpr (kBarycentric) {
    detail::transpose32(_mm_load_ps(b1x), _mm_load_ps(b1y), _mm_load_ps(b2x), _mm_load_ps(b2y), bary);
    detail::transpose32(iw[0], iw[1], iw[2], _mm_setzero_ps(), invW);
  }
  unsigned written = 0;
  for (unsigned m = accept; m; m &= m - 1) {
    const int l = __builtin_ctz(m);
    SetupTriangle<N>& o = out[written++];
    char* const bytes = reinterpret_cast<char*>(&o);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(bytes), edgesA[l]);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(bytes + 32), edgesB[l]);
    o.edge[2].stepY = sy2[l];
    _mm_storeu_ps(reinterpret_cast<float*>(bytes + 72), bounds[l]);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(bytes + 88), depthPlane[l]);
    o.primitiveId = primitiveId[l];
    o.frontFacing = (frontBits >> l) & 1u;
    o.line = false;
    o.small = (smallBits >> l) & 1u;
    o.lineEdge = {0, 0, 0};
    if constexpr (kBarycentric) {
      _mm_storeu_ps(reinterpret_cast<float*>(bytes + 152), bary[l]);
      _mm_storeu_ps(reinterpret_cast<float*>(bytes + 168), invW[l]);
    }
  }
  return accept;
}

} // namespace NPRT_ISA
} // namespace nprt::raster
#endif
