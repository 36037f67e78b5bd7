#pragma once
// One description of a group of lanes, after llvmpipe's lp_type (gallivm/lp_bld_type.h): a step
// of the pipeline written once as a template over Lanes<W> runs W fragments at a time, and every
// operation here is the scalar IEEE operation lane by lane (no fused multiply-add, no
// approximation), so each width gives each lane the bits the scalar build gives it. Width 1 is
// plain float, double and int, for the baseline build (isa.hpp); width 8 is the AVX2 build's,
// whose Float, UInt and Bool the styles' 8-lane compilation uses too (shading's
// style_math_wide.hpp).
//
// Besides arithmetic, a width gives the moves between the records the pipeline keeps per
// primitive and the lanes: rows() reads the same run of fields from W records (row(l) gives
// lane l's) into one lane vector per field (a transpose), rowsThenPair() three doubles and two
// floats, and transposeRows() turns W vectors computed one per lane (a
// record's varyings side by side) into one vector per varying.

#include "nprt/raster/isa.hpp"

#include <cstdint>

#if defined(NPRT_BUILD_AVX2)
#include "nprt/raster/lanes_avx2.hpp"

#include <immintrin.h>
#endif

namespace nprt::raster {
inline namespace NPRT_ISA {

template <int W> struct Lanes;

/// One lane: the scalar types themselves.
template <> struct Lanes<1> {
  static constexpr int kWidth = 1;
  using Float = float;
  using Double = double;
  using Bool = bool;
  static Float load(const float* p) { return *p; }
  /// The first `count` (here 1) floats at p.
  static Float loadPart(const float* p, int /*count*/) { return *p; }
  static void store(float* p, Float v) { *p = v; }
  static Float fromInts(const int* p) { return static_cast<float>(*p); }
  static Double widen(Float v) { return v; }
  static Float narrow(Double v) { return static_cast<float>(v); }
  static Float select(Float x, Float y, Bool b) { return b ? y : x; }
  /// out[k] = row(0)[k], for K fields of the lane's record (row(l): where lane l's run of fields
  /// starts).
  template <class T, int K, class Row> static void rows(Row row, T (&out)[K]) {
    for (int k = 0; k < K; ++k) out[k] = row(0)[k];
  }
  /// Three doubles, then two floats: out, first and second.
  template <class Row> static void rowsThenPair(Row row, Double (&out)[3], Float& first, Float& second) {
    rows(row, out);
    const auto* pair = reinterpret_cast<const float*>(row(0) + 3);
    first = pair[0], second = pair[1];
  }
  static void transposeRows(Float (&)[1]) {}
};

#if defined(NPRT_BUILD_AVX2)
namespace lanes8 {

/// A GLSL `if (b)` runs its body for the whole group of lanes when b holds on any of them: a body
/// may only assign what a per-lane select after it keeps (styles.glsl's tamFragment).
struct Bool {
  __m256 m; ///< all ones where true
  explicit operator bool() const { return _mm256_movemask_ps(m) != 0; }
};
inline Bool operator||(Bool a, Bool b) { return {_mm256_or_ps(a.m, b.m)}; }

// Constructors from scalars are constexpr (GCC's vector brace initialisation): the styles'
// constants at namespace scope are then constant-initialised, so no AVX instruction runs at
// start-up on a machine without AVX2.
struct Float {
  __m256 v;
  Float() = default;
  constexpr Float(float x) : v{x, x, x, x, x, x, x, x} {} // NOLINT: GLSL's literals are floats
  constexpr explicit Float(__m256 x) : v(x) {}
  explicit Float(struct UInt u);
};

struct UInt {
  __m256i v;
  constexpr UInt(unsigned x) // NOLINT
      : v{static_cast<long long>((std::uint64_t{x} << 32) | x), static_cast<long long>((std::uint64_t{x} << 32) | x),
          static_cast<long long>((std::uint64_t{x} << 32) | x), static_cast<long long>((std::uint64_t{x} << 32) | x)} {}
  constexpr explicit UInt(__m256i x) : v(x) {}
};
inline UInt operator+(UInt a, UInt b) { return UInt(_mm256_add_epi32(a.v, b.v)); }
inline UInt operator&(UInt a, UInt b) { return UInt(_mm256_and_si256(a.v, b.v)); }
inline UInt operator>>(UInt a, unsigned n) { return UInt(_mm256_srli_epi32(a.v, static_cast<int>(n))); }
/// float(uint), correctly rounded as the scalar conversion: the high and low 16 bits are exact
/// floats, and their sum is rounded once.
inline Float::Float(UInt u) {
  const __m256 hi = _mm256_cvtepi32_ps(_mm256_srli_epi32(u.v, 16));
  const __m256 lo = _mm256_cvtepi32_ps(_mm256_and_si256(u.v, _mm256_set1_epi32(0xFFFF)));
  v = _mm256_add_ps(_mm256_mul_ps(hi, _mm256_set1_ps(65536.0F)), lo);
}

inline Float operator+(Float a, Float b) { return Float(_mm256_add_ps(a.v, b.v)); }
inline Float operator-(Float a, Float b) { return Float(_mm256_sub_ps(a.v, b.v)); }
inline Float operator*(Float a, Float b) { return Float(_mm256_mul_ps(a.v, b.v)); }
inline Float operator/(Float a, Float b) { return Float(_mm256_div_ps(a.v, b.v)); }
inline Float operator-(Float a) { return Float(_mm256_xor_ps(a.v, _mm256_set1_ps(-0.0F))); }
inline Bool operator<(Float a, Float b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_LT_OQ)}; }
inline Bool operator>(Float a, Float b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_GT_OQ)}; }
inline Bool operator<=(Float a, Float b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_LE_OQ)}; }
inline Bool operator>=(Float a, Float b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_GE_OQ)}; }
/// b ? y : x, lane by lane.
inline Float select(Float x, Float y, Bool b) { return Float(_mm256_blendv_ps(x.v, y.v, b.m)); }
/// The vector itself (lanes_avx2.hpp's transposes take it).
[[gnu::always_inline]] inline __m256& vec(Float& f) { return f.v; }

/// Eight doubles, as two halves of four (lanes 0-3, 4-7).
struct Double {
  __m256d h[2];
};
inline Double operator+(Double a, Double b) { return {{_mm256_add_pd(a.h[0], b.h[0]), _mm256_add_pd(a.h[1], b.h[1])}}; }
inline Double operator-(Double a, Double b) { return {{_mm256_sub_pd(a.h[0], b.h[0]), _mm256_sub_pd(a.h[1], b.h[1])}}; }
inline Double operator*(Double a, Double b) { return {{_mm256_mul_pd(a.h[0], b.h[0]), _mm256_mul_pd(a.h[1], b.h[1])}}; }

} // namespace lanes8

/// Eight lanes of AVX2.
template <> struct Lanes<8> {
  static constexpr int kWidth = 8;
  using Float = lanes8::Float;
  using Double = lanes8::Double;
  using Bool = lanes8::Bool;
  static Float load(const float* p) { return Float(_mm256_loadu_ps(p)); }
  /// The first `count` (1 .. 8) floats at p; the others 0, and nothing read past p + count.
  static Float loadPart(const float* p, int count) {
    const __m256i mask = _mm256_cmpgt_epi32(_mm256_set1_epi32(count), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
    return Float(_mm256_maskload_ps(p, mask));
  }
  /// p aligned to 32 bytes (a [varying][lane] row of eight).
  static void store(float* p, Float v) { _mm256_store_ps(p, v.v); }
  static Float fromInts(const int* p) {
    return Float(_mm256_cvtepi32_ps(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p))));
  }
  static Double widen(Float v) {
    return {{_mm256_cvtps_pd(detail::half4(v.v, 0)), _mm256_cvtps_pd(detail::half4(v.v, 1))}};
  }
  static Float narrow(Double v) { return Float(_mm256_set_m128(_mm256_cvtpd_ps(v.h[1]), _mm256_cvtpd_ps(v.h[0]))); }
  static Float select(Float x, Float y, Bool b) { return lanes8::select(x, y, b); }
  /// out[k] lane l = row(l)[k], k < K <= 8: eight loads of eight floats, transposed (each run
  /// may be read 8 floats long).
  template <int K, class Row> static void rows(Row row, Float (&out)[K]) {
    static_assert(K <= 8);
    __m256 r[8];
    for (int l = 0; l < 8; ++l) r[l] = _mm256_loadu_ps(row(l));
    detail::transpose8(r);
    for (int k = 0; k < K; ++k) out[k] = Float(r[k]);
  }
  /// Three doubles, then two floats, a record: four loads of four doubles a half, transposed, the
  /// fourth split into its floats.
  template <class Row> static void rowsThenPair(Row row, Double (&out)[3], Float& first, Float& second) {
    __m256d pair[2];
    for (int h = 0; h < 2; ++h) {
      __m256d r[4];
      for (int l = 0; l < 4; ++l) r[l] = _mm256_loadu_pd(row(4 * h + l));
      detail::transpose4(r);
      for (int k = 0; k < 3; ++k) out[k].h[h] = r[k];
      pair[h] = r[3];
    }
    detail::splitPairs(_mm256_castpd_ps(pair[0]), _mm256_castpd_ps(pair[1]), first.v, second.v);
  }
  static void transposeRows(Float (&r)[8]) { detail::transpose8(r); }
};
#endif

} // namespace NPRT_ISA
} // namespace nprt::raster
