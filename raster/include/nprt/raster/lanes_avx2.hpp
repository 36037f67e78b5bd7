#pragma once
// Lane shuffles of the AVX2 build (isa.hpp): the transposes of pass 2's interpolation
// (visibility.hpp), and the split of interleaved pairs into their first and second members in lane
// order, which the interpolation and the 3D sampler's pair gathers (sample_linear3d.hpp) share;
// the halves of a vector, which pass 1's two-row layout stores row by row; the compress of a
// vector's chosen lanes, with which pass 2 lists the written pixels.

#include "nprt/raster/isa.hpp"

#if defined(NPRT_BUILD_AVX2)
#include <immintrin.h>

#include <array>
#include <cstdint>

namespace nprt::raster {
inline namespace NPRT_ISA {
namespace detail {

[[gnu::always_inline]] inline __m256& vec(__m256& v) { return v; }
/// r[j][l] = r[l][j] for eight rows of eight floats (__m256, or a type whose vec() is its __m256:
/// lanes.hpp's Float, transposed in place, which GCC otherwise moved through the stack).
template <class V> [[gnu::always_inline]] inline void transpose8(V (&r)[8]) {
  __m256 t[8], u[8];
  for (int i = 0; i < 8; i += 2)
    t[i] = _mm256_unpacklo_ps(vec(r[i]), vec(r[i + 1])), t[i + 1] = _mm256_unpackhi_ps(vec(r[i]), vec(r[i + 1]));
  for (int i = 0; i < 8; i += 4) {
    u[i] = _mm256_shuffle_ps(t[i], t[i + 2], _MM_SHUFFLE(1, 0, 1, 0));
    u[i + 1] = _mm256_shuffle_ps(t[i], t[i + 2], _MM_SHUFFLE(3, 2, 3, 2));
    u[i + 2] = _mm256_shuffle_ps(t[i + 1], t[i + 3], _MM_SHUFFLE(1, 0, 1, 0));
    u[i + 3] = _mm256_shuffle_ps(t[i + 1], t[i + 3], _MM_SHUFFLE(3, 2, 3, 2));
  }
  for (int i = 0; i < 4; ++i) {
    vec(r[i]) = _mm256_permute2f128_ps(u[i], u[i + 4], 0x20);
    vec(r[i + 4]) = _mm256_permute2f128_ps(u[i], u[i + 4], 0x31);
  }
}
/// r[j][l] = r[l][j] for four rows of four doubles.
[[gnu::always_inline]] inline void transpose4(__m256d (&r)[4]) {
  const __m256d t0 = _mm256_unpacklo_pd(r[0], r[1]), t1 = _mm256_unpackhi_pd(r[0], r[1]);
  const __m256d t2 = _mm256_unpacklo_pd(r[2], r[3]), t3 = _mm256_unpackhi_pd(r[2], r[3]);
  r[0] = _mm256_permute2f128_pd(t0, t2, 0x20), r[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
  r[2] = _mm256_permute2f128_pd(t0, t2, 0x31), r[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
}
[[gnu::always_inline]] inline __m128 half4(__m256 a, int h) {
  return h ? _mm256_extractf128_ps(a, 1) : _mm256_castps256_ps128(a);
}
[[gnu::always_inline]] inline __m128i half4i(__m256i a, int h) {
  return h ? _mm256_extracti128_si256(a, 1) : _mm256_castsi256_si128(a);
}

/// Eight lanes' (a, b) pairs, lanes 0-3 in lo = (a0 b0 a1 b1 | a2 b2 a3 b3) and 4-7 in hi likewise,
/// as first = (a0 .. a7) and second = (b0 .. b7): shuffled to (a0 a1 a4 a5 | a2 a3 a6 a7), then the
/// 64-bit quarters put in lane order.
[[gnu::always_inline]] inline void splitPairs(__m256 lo, __m256 hi, __m256& first, __m256& second) {
  first = _mm256_castpd_ps(
      _mm256_permute4x64_pd(_mm256_castps_pd(_mm256_shuffle_ps(lo, hi, _MM_SHUFFLE(2, 0, 2, 0))), 0xD8));
  second = _mm256_castpd_ps(
      _mm256_permute4x64_pd(_mm256_castps_pd(_mm256_shuffle_ps(lo, hi, _MM_SHUFFLE(3, 1, 3, 1))), 0xD8));
}

/// The lanes of `v` whose bit is set in `mask` (eight bits), moved to the front in lane order (AVX2
/// has no compress instruction: a permutation per mask, from a table of 256 entries of eight
/// byte-sized lane indices, 2 KB).
[[gnu::always_inline]] inline __m256i compressLanes(__m256i v, unsigned mask) {
  static constexpr auto kTable = [] {
    std::array<std::uint64_t, 256> t{};
    for (unsigned m = 0; m < 256; ++m) {
      int out = 0;
      for (int l = 0; l < 8; ++l)
        if (m >> l & 1u) t[m] |= std::uint64_t(l) << (8 * out++);
    }
    return t;
  }();
  const __m256i perm = _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(&kTable[mask])));
  return _mm256_permutevar8x32_epi32(v, perm);
}

} // namespace detail
} // namespace NPRT_ISA
} // namespace nprt::raster
#endif
