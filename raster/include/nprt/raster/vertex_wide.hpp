#pragma once
// The vertex stage's fixed-function part eight vertices at a time (AVX2 build only): the
// outcodes (clip.hpp, ClipPlanes::outcode) and the projection (setup.hpp, project) of eight
// clip-space positions, and the store of the eight vertices into the stage's arrays, for a shader
// that shades eight vertices at once (shader.hpp, vertex8). The same IEEE operations in the same
// order as the one-at-a-time functions (intrinsics: nothing contracted; the viewport transform's
// multiply-add fused as fusedMultiplyAdd fuses it; cvtps2dq rounds as cvtss2si), so the same bits:
// test_raster_vertex_wide checks each against them. One at a time they were some 28 cycles a
// vertex, a branch per clip plane and per projected vertex among them (horse, 1080p: 0.34 ms of
// the depth-only frame at one thread).

#include "nprt/raster/clip.hpp"
#include "nprt/raster/isa.hpp"
#include "nprt/raster/lanes_avx2.hpp"
#include "nprt/raster/setup.hpp"

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#if defined(NPRT_BUILD_AVX2)
#include <immintrin.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace nprt::raster {
inline namespace NPRT_ISA {

/// What a shader's vertex8 makes of eight vertices: gl_Position and the varyings, [component][lane].
template <int N> struct VertexLanes {
  alignas(32) float position[4][8];
  alignas(32) float varying[N > 0 ? N : 1][8];
};

namespace detail {

/// ClipPlanes::outcode of eight positions (x, y, z, w lanes): bit p where !(distance >= 0),
/// NaN outside every plane (an unordered compare is true for "not greater or equal").
[[gnu::always_inline]] inline __m256i outcodes8(const ClipPlanes& planes, __m256 x, __m256 y, __m256 z, __m256 w) {
  const __m256 gx = _mm256_set1_ps(planes.guardX), gy = _mm256_set1_ps(planes.guardY);
  const __m256 d[ClipPlanes::kCount] = {_mm256_add_ps(z, w),
                                        _mm256_sub_ps(w, z),
                                        _mm256_sub_ps(w, _mm256_set1_ps(kMinW)),
                                        _mm256_sub_ps(_mm256_mul_ps(gx, w), x),
                                        _mm256_add_ps(_mm256_mul_ps(gx, w), x),
                                        _mm256_sub_ps(_mm256_mul_ps(gy, w), y),
                                        _mm256_add_ps(_mm256_mul_ps(gy, w), y)};
  __m256i code = _mm256_setzero_si256();
  for (int p = 0; p < ClipPlanes::kCount; ++p)
    code = _mm256_or_si256(code,
                           _mm256_and_si256(_mm256_castps_si256(_mm256_cmp_ps(d[p], _mm256_setzero_ps(), _CMP_NGE_UQ)),
                                            _mm256_set1_epi32(1 << p)));
  return code;
}

/// project() of eight positions into out[0 .. 7]: toWindow, then snap.
[[gnu::always_inline]] inline void project8(__m256 x, __m256 y, __m256 z, __m256 w, const Viewport& vp,
                                            ProjectedVertex* out) {
  const float sx = 0.5F * static_cast<float>(vp.width), tx = static_cast<float>(vp.x) + sx;
  const float sy = 0.5F * static_cast<float>(vp.height), ty = static_cast<float>(vp.y) + sy;
  const __m256 invW = _mm256_div_ps(_mm256_set1_ps(1.0F), w), half = _mm256_set1_ps(0.5F);
  const __m256 wx = _mm256_fmadd_ps(_mm256_mul_ps(x, invW), _mm256_set1_ps(sx), _mm256_set1_ps(tx));
  const __m256 wy = _mm256_fmadd_ps(_mm256_mul_ps(y, invW), _mm256_set1_ps(sy), _mm256_set1_ps(ty));
  const __m256 wz = _mm256_fmadd_ps(_mm256_mul_ps(z, invW), half, half);
  const __m256 one = _mm256_set1_ps(static_cast<float>(kFixedOne));
  const __m256i X = _mm256_cvtps_epi32(_mm256_mul_ps(_mm256_sub_ps(wx, half), one));
  const __m256i Y = _mm256_cvtps_epi32(_mm256_mul_ps(_mm256_sub_ps(wy, half), one));
  // (x, y, z, 1/w) of each lane by two 4x4 transposes, (X, Y) by an interleave.
  __m256 r0 = wx, r1 = wy, r2 = wz, r3 = invW;
  const __m256 t0 = _mm256_unpacklo_ps(r0, r1), t1 = _mm256_unpackhi_ps(r0, r1);
  const __m256 t2 = _mm256_unpacklo_ps(r2, r3), t3 = _mm256_unpackhi_ps(r2, r3);
  r0 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(1, 0, 1, 0)), r1 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(3, 2, 3, 2));
  r2 = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(1, 0, 1, 0)), r3 = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(3, 2, 3, 2));
  const __m128 wv[8] = {_mm256_castps256_ps128(r0),   _mm256_castps256_ps128(r1),   _mm256_castps256_ps128(r2),
                        _mm256_castps256_ps128(r3),   _mm256_extractf128_ps(r0, 1), _mm256_extractf128_ps(r1, 1),
                        _mm256_extractf128_ps(r2, 1), _mm256_extractf128_ps(r3, 1)};
  const __m256i xyLo = _mm256_unpacklo_epi32(X, Y), xyHi = _mm256_unpackhi_epi32(X, Y); // lanes 0 1 4 5, 2 3 6 7
  alignas(32) std::int64_t xy[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(xy), xyLo);
  _mm256_store_si256(reinterpret_cast<__m256i*>(xy + 4), xyHi);
  static constexpr int kLane[8] = {0, 1, 4, 5, 2, 3, 6, 7}; // xy[j] holds lane kLane[j]
  static_assert(sizeof(ProjectedVertex) == 24 && offsetof(ProjectedVertex, X) == 16);
  for (int l = 0; l < 8; ++l) _mm_storeu_ps(&out[l].w.x, wv[l]);
  for (int j = 0; j < 8; ++j) std::memcpy(&out[kLane[j]].X, &xy[j], sizeof xy[j]);
}

/// The vertex stage's outputs of eight vertices first .. first + 7 into v, p, o (each indexed from
/// the first): gl_Position and varyings [0, K), the outcode, and where it is 0 the projection
/// (elsewhere p is written too, and never read: setup reads the projection of unclipped
/// primitives only). The vertices' floats (gl_Position, then the varyings) eight rows at a time,
/// transposed (the last eight rows overlap the ones before where there are not eight more):
/// one store a vertex each, not one a float.
template <int K, int N> [[gnu::always_inline]] inline void storeVertices8(const VertexLanes<N>& in,
                                                                          const ClipPlanes& planes, const Viewport& vp,
                                                                          ClipVertex<N>* v, ProjectedVertex* p,
                                                                          std::uint32_t* o) {
  const __m256 x = _mm256_load_ps(in.position[0]), y = _mm256_load_ps(in.position[1]);
  const __m256 z = _mm256_load_ps(in.position[2]), w = _mm256_load_ps(in.position[3]);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(o), outcodes8(planes, x, y, z, w));
  project8(x, y, z, w, vp, p);
  constexpr int kRows = 4 + K;
  static_assert(offsetof(ClipVertex<N>, varying) == sizeof(glm::vec4) && K <= N);
  auto row = [&in](int j) { return j < 4 ? in.position[j] : in.varying[j - 4]; };
  if constexpr (kRows >= 8) {
    for (int b = 0; b < kRows; b += 8) {
      const int start = std::min(b, kRows - 8);
      __m256 r[8];
      for (int j = 0; j < 8; ++j) r[j] = _mm256_load_ps(row(start + j));
      transpose8(r);
      for (int l = 0; l < 8; ++l) _mm256_storeu_ps(reinterpret_cast<float*>(&v[l]) + start, r[l]);
    }
  } else {
    for (int l = 0; l < 8; ++l)
      for (int j = 0; j < kRows; ++j) reinterpret_cast<float*>(&v[l])[j] = row(j)[l];
  }
}

/// Eight consecutive vec3 (p[0] .. p[7], 96 bytes) as x, y, z lanes: three loads, each lane's
/// component picked from them by a permutation and two blends.
[[gnu::always_inline]] inline void lanesOfVec3(const glm::vec3* p, __m256& x, __m256& y, __m256& z) {
  static_assert(sizeof(glm::vec3) == 12);
  const float* f = &p[0].x;
  const __m256 a = _mm256_loadu_ps(f), b = _mm256_loadu_ps(f + 8), c = _mm256_loadu_ps(f + 16);
  // a = x0 y0 z0 x1 y1 z1 x2 y2, b = z2 x3 y3 z3 x4 y4 z4 x5, c = y5 z5 x6 y6 z6 x7 y7 z7
  const __m256i ix = _mm256_setr_epi32(0, 3, 6, 1, 4, 7, 2, 5), iy = _mm256_setr_epi32(1, 4, 7, 2, 5, 0, 3, 6);
  const __m256i iz = _mm256_setr_epi32(2, 5, 0, 3, 6, 1, 4, 7);
  x = _mm256_blend_ps(_mm256_blend_ps(_mm256_permutevar8x32_ps(a, ix), _mm256_permutevar8x32_ps(b, ix), 0x38),
                      _mm256_permutevar8x32_ps(c, ix), 0xC0);
  y = _mm256_blend_ps(_mm256_blend_ps(_mm256_permutevar8x32_ps(a, iy), _mm256_permutevar8x32_ps(b, iy), 0x18),
                      _mm256_permutevar8x32_ps(c, iy), 0xE0);
  z = _mm256_blend_ps(_mm256_blend_ps(_mm256_permutevar8x32_ps(a, iz), _mm256_permutevar8x32_ps(b, iz), 0x1C),
                      _mm256_permutevar8x32_ps(c, iz), 0xE0);
}

} // namespace detail
} // namespace NPRT_ISA
} // namespace nprt::raster
#endif
