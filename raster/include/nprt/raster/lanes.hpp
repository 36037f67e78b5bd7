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

#include "nprt/core/assert.hpp"
#include "nprt/raster/isa.hpp"
#include "nprt/raster/round.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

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
  using Int = std::int32_t;
  using UInt = std::uint32_t;
  static Float load(const float* p) { return *p; }
  /// The first `count` (here 1) floats at p.
  static Float loadPart(const float* p, int /*count*/) { return *p; }
  static void store(float* p, Float v) { *p = v; }
  static Float fromInts(const int* p) { return static_cast<float>(*p); }
  static Double widen(Float v) { return v; }
  static Float narrow(Double v) { return static_cast<float>(v); }
  static Float select(Float x, Float y, Bool b) { return b ? y : x; }
  /// `bit` where b holds, else 0.
  static UInt bitWhere(Bool b, std::uint32_t bit) { return b ? bit : 0u; }
  static bool any(Bool b) { return b; }
  static bool all(Bool b) { return b; }
  /// std::floor without a library call (baseline x86-64 has no roundss): exact for every float
  /// (|x| >= 2^23, inf and NaN are their own floor; the sign of a floor is its argument's).
  static Float floor(Float x) {
    if (!(std::fabs(x) < 8388608.0F)) return x;
    const auto t = static_cast<float>(static_cast<int>(x));
    return std::copysign(t > x ? t - 1.0F : t, x);
  }
  static Float abs(Float x) { return std::fabs(x); }
  /// min(x, y) = y < x ? y : x, max(x, y) = x < y ? y : x (glm's and SSE's minps / maxps order).
  static Float min(Float x, Float y) { return y < x ? y : x; }
  static Float max(Float x, Float y) { return x < y ? y : x; }
  static Int min(Int x, Int y) { return y < x ? y : x; }
  static Int max(Int x, Int y) { return x < y ? y : x; }
  /// All ones where b holds, else 0.
  static Int mask(Bool b) { return b ? -1 : 0; }
  static Float toFloat(Int x) { return static_cast<float>(x); }
  /// Truncated toward zero (cvttss2si; the value in range).
  static Int truncToInt(Float x) { return static_cast<Int>(x); }
  /// table[index].
  static Int gather(const std::int32_t* table, Int index) { return table[index]; }
  static Float gather(const float* table, Int index) { return table[index]; }
  /// table[index] and table[index + 1].
  static void gatherPair(const float* table, Int index, Float& first, Float& second) {
    first = table[index], second = table[index + 1];
  }
  /// x >> n, logical (as unsigned).
  static Int shiftRight(Int x, int n) { return static_cast<Int>(static_cast<std::uint32_t>(x) >> n); }
  /// k / 255, correctly rounded (k a whole number 0 .. 255).
  static Float div255(Float k) { return k / 255.0F; }
  static void store(std::uint32_t* p, UInt v) { *p = v; }
  /// a b + c rounded once (round.hpp's fusedMultiplyAdd).
  static Float fma(Float a, Float b, Float c) { return fusedMultiplyAdd(a, b, c); }
  /// Round to nearest, ties to even (cvtss2si, round.hpp).
  static Int roundToInt(Float x) { return raster::roundToInt(x); }
  /// row(0)[k] = rows[k]: K floats into the lane's record.
  template <int K, class Row> static void storeRows(const Float (&rows)[K], Row row) {
    for (int k = 0; k < K; ++k) row(0)[k] = rows[k];
  }
  /// row(0)[0] = a, row(0)[1] = b: a pair of ints into the lane's record.
  template <class Row> static void storePairs(Int a, Int b, Row row) { row(0)[0] = a, row(0)[1] = b; }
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

  // Triangle setup's lanes (setup.hpp): 64-bit integers for the edge functions, 32-bit masks for
  // the compares of Int and Float, 64-bit ones for those of Int64 and Double.
  using Int64 = std::int64_t;
  using Bool64 = bool;
  /// Four 64-bit or four 32-bit fields of a record, one lane's (transpose, storeRow).
  using Row64 = std::array<std::int64_t, 4>;
  using Row32 = std::array<std::uint32_t, 4>;
  static Int64 widen(Int x) { return x; }
  /// a b of lanes that hold int32 values, exact.
  static Int64 mul32(Int64 a, Int64 b) { return a * b; }
  template <class T> static T select(T x, T y, bool b) { return b ? y : x; }
  static Double abs(Double x) { return std::fabs(x); }
  /// Bit l set where lane l holds.
  static unsigned bits(bool b) { return b ? 1u : 0u; }
  template <class T> static T lane(T v, int /*l*/) { return v; }
  static Double loadDouble(const double* p) { return *p; }
  static Int64 asInt64(Double x) { return std::bit_cast<Int64>(x); }
  /// The 64-bit lane whose low half is x and high half y (a record's pair of floats).
  static Int64 pair(Float x, Float y) {
    const float xy[2] = {x, y};
    return std::bit_cast<Int64>(xy);
  }
  /// The pair of ints at row(0).
  template <class Row> static void pairs(Row row, Int& a, Int& b) { a = row(0)[0], b = row(0)[1]; }
  static void transpose(Int64 a, Int64 b, Int64 c, Int64 d, Row64 (&out)[1]) { out[0] = {a, b, c, d}; }
  template <class T> static void transpose(T a, T b, T c, T d, Row32 (&out)[1]) {
    out[0] = {std::bit_cast<std::uint32_t>(a), std::bit_cast<std::uint32_t>(b), std::bit_cast<std::uint32_t>(c),
              std::bit_cast<std::uint32_t>(d)};
  }
  template <class Row> static void storeRow(void* p, const Row& r) { std::memcpy(p, r.data(), sizeof r); }

  // Passes 1 and 2's (visibility.hpp): in pass 1 the lanes as rows of kCols pixels, row r at p[r].
  static Int loadInt(const std::int32_t* p) { return *p; }
  static void storeInt(std::int32_t* p, Int v) { *p = v; }
  /// 0 .. W - 1.
  static Int laneIndex() { return 0; }
  /// The lanes whose bit is set in `mask` moved to the front, in lane order.
  static Int compress(Int v, unsigned /*mask*/) { return v; }
  /// table[index] where `mask` holds, else 0 (nothing read).
  static Int maskGather(const std::int32_t* table, Int index, Bool mask) { return mask ? table[index] : 0; }
  /// !a && b.
  static Bool andNot(Bool a, Bool b) { return !a && b; }
  /// max(x, 0) then min(., 1), in maxpd / minpd's order: NaN and -0 give +0.
  static Double clampUnit(Double x) {
    const double m = x > 0.0 ? x : 0.0;
    return m < 1.0 ? m : 1.0;
  }
  /// Round to nearest, ties to even (cvtsd2si; the value in range).
  static Int roundToInt(Double x) { return static_cast<Int>(roundToInt64(x)); }
  /// The lanes of p's rows where `mask` holds, 0 elsewhere; nothing read elsewhere.
  template <int kCols> static Int maskLoadRows(std::uint32_t* const (&p)[1], Bool mask) {
    return mask ? static_cast<Int>(*p[0]) : 0;
  }
  template <int kCols> static void maskStoreRows(std::uint32_t* const (&p)[1], Bool mask, Int v) {
    if (mask) *p[0] = static_cast<std::uint32_t>(v);
  }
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
/// Not, lane by lane (so !(a >= b) holds where a or b is NaN, as in scalar code).
inline Bool operator!(Bool a) { return {_mm256_xor_ps(a.m, _mm256_castsi256_ps(_mm256_set1_epi32(-1)))}; }
inline Bool operator&&(Bool a, Bool b) { return {_mm256_and_ps(a.m, b.m)}; }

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
inline UInt operator|(UInt a, UInt b) { return UInt(_mm256_or_si256(a.v, b.v)); }
/// Signed 32-bit lanes.
struct Int {
  __m256i v;
  Int() = default;
  Int(std::int32_t x) : v(_mm256_set1_epi32(x)) {} // NOLINT: a constant broadcast
  explicit Int(__m256i x) : v(x) {}
};
inline Int operator+(Int a, Int b) { return Int(_mm256_add_epi32(a.v, b.v)); }
inline Int operator-(Int a, Int b) { return Int(_mm256_sub_epi32(a.v, b.v)); }
inline Int operator*(Int a, Int b) { return Int(_mm256_mullo_epi32(a.v, b.v)); } // the low 32 bits
inline Int operator&(Int a, Int b) { return Int(_mm256_and_si256(a.v, b.v)); }
inline Int operator|(Int a, Int b) { return Int(_mm256_or_si256(a.v, b.v)); }
inline Bool operator==(Int a, Int b) { return {_mm256_castsi256_ps(_mm256_cmpeq_epi32(a.v, b.v))}; }
inline Bool operator>(Int a, Int b) { return {_mm256_castsi256_ps(_mm256_cmpgt_epi32(a.v, b.v))}; }
inline Bool operator<(Int a, Int b) { return {_mm256_castsi256_ps(_mm256_cmpgt_epi32(b.v, a.v))}; }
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
inline Bool operator!=(Float a, Float b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_NEQ_UQ)}; }
/// b ? y : x, lane by lane.
inline Float select(Float x, Float y, Bool b) { return Float(_mm256_blendv_ps(x.v, y.v, b.m)); }
/// The vector itself (lanes_avx2.hpp's transposes take it).
[[gnu::always_inline]] inline __m256& vec(Float& f) { return f.v; }

/// Eight doubles, as two halves of four (lanes 0-3, 4-7).
struct Double {
  __m256d h[2];
  Double() = default;
  Double(double x) : h{_mm256_set1_pd(x), _mm256_set1_pd(x)} {} // NOLINT: a constant broadcast
  Double(__m256d lo, __m256d hi) : h{lo, hi} {}
};
inline Double operator+(Double a, Double b) { return {_mm256_add_pd(a.h[0], b.h[0]), _mm256_add_pd(a.h[1], b.h[1])}; }
inline Double operator-(Double a, Double b) { return {_mm256_sub_pd(a.h[0], b.h[0]), _mm256_sub_pd(a.h[1], b.h[1])}; }
inline Double operator*(Double a, Double b) { return {_mm256_mul_pd(a.h[0], b.h[0]), _mm256_mul_pd(a.h[1], b.h[1])}; }

} // namespace lanes8

/// Eight lanes of AVX2.
template <> struct Lanes<8> {
  static constexpr int kWidth = 8;
  using Float = lanes8::Float;
  using Double = lanes8::Double;
  using Bool = lanes8::Bool;
  using Int = lanes8::Int;
  using UInt = lanes8::UInt;
  static Float load(const float* p) { return Float(_mm256_loadu_ps(p)); }
  /// The first `count` (1 .. 8) floats at p; the others 0, and nothing read past p + count.
  static Float loadPart(const float* p, int count) {
    NPRT_ASSERT(count >= 1 && count <= 8);
    const __m256i mask = _mm256_cmpgt_epi32(_mm256_set1_epi32(count), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
    return Float(_mm256_maskload_ps(p, mask));
  }
  /// p aligned to 32 bytes (a [varying][lane] row of eight).
  static void store(float* p, Float v) { _mm256_store_ps(p, v.v); }
  static Float fromInts(const int* p) {
    return Float(_mm256_cvtepi32_ps(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p))));
  }
  static Double widen(Float v) {
    return {_mm256_cvtps_pd(detail::half4(v.v, 0)), _mm256_cvtps_pd(detail::half4(v.v, 1))};
  }
  static Float narrow(Double v) { return Float(_mm256_set_m128(_mm256_cvtpd_ps(v.h[1]), _mm256_cvtpd_ps(v.h[0]))); }
  static Float select(Float x, Float y, Bool b) { return lanes8::select(x, y, b); }
  static float lane(Float v, int l) {
    alignas(32) float x[8];
    _mm256_store_ps(x, v.v);
    return x[l];
  }
  static bool any(Bool b) { return _mm256_movemask_ps(b.m) != 0; }
  static bool all(Bool b) { return _mm256_movemask_ps(b.m) == 0xFF; }
  static Float floor(Float x) { return Float(_mm256_floor_ps(x.v)); }
  static Float abs(Float x) { return Float(_mm256_andnot_ps(_mm256_set1_ps(-0.0F), x.v)); }
  // minps (a, b) is a < b ? a : b, maxps (a, b) a > b ? a : b: both as Lanes<1>'s, NaN and signed
  // zeros included.
  static Float min(Float x, Float y) { return Float(_mm256_min_ps(y.v, x.v)); }
  static Float max(Float x, Float y) { return Float(_mm256_max_ps(y.v, x.v)); }
  static Int min(Int x, Int y) { return Int(_mm256_min_epi32(x.v, y.v)); }
  static Int max(Int x, Int y) { return Int(_mm256_max_epi32(x.v, y.v)); }
  static Int mask(Bool b) { return Int(_mm256_castps_si256(b.m)); }
  static Float toFloat(Int x) { return Float(_mm256_cvtepi32_ps(x.v)); }
  static Int truncToInt(Float x) { return Int(_mm256_cvttps_epi32(x.v)); }
  static Int gather(const std::int32_t* table, Int index) { return Int(_mm256_i32gather_epi32(table, index.v, 4)); }
  static Int shiftRight(Int x, int n) { return Int(_mm256_srli_epi32(x.v, n)); }
  static Float gather(const float* table, Int index) { return Float(_mm256_i32gather_ps(table, index.v, 4)); }
  /// Texels i and i + 1 of eight lanes: two gathers of four 8-byte pairs, split into the lanes'
  /// first and second texels (the same floats as two 4-byte gathers). GCC 12's avx2intrin.h
  /// passes _mm256_undefined_pd() as the gather's source, which -Wmaybe-uninitialized flags (a
  /// false positive; the masked form with a zero source measured slower).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
  [[gnu::always_inline]] static void gatherPair(const float* table, Int index, Float& first, Float& second) {
    const auto* pairs = reinterpret_cast<const double*>(table);
    const __m256 lo = _mm256_castpd_ps(_mm256_i32gather_pd(pairs, _mm256_castsi256_si128(index.v), 4));
    const __m256 hi = _mm256_castpd_ps(_mm256_i32gather_pd(pairs, _mm256_extracti128_si256(index.v, 1), 4));
    detail::splitPairs(lo, hi, first.v, second.v);
  }
#pragma GCC diagnostic pop
  /// k / 255 without a division: q = k (1/255), then one Newton step on the exact remainder,
  /// q + fma(-q, 255, k) (1/255); for every k in 0 .. 255 this is the correctly rounded k / 255
  /// (checked exhaustively, tests/test_tam.cpp), a third of a division's cost.
  static Float div255(Float k) {
    const __m256 inverse = _mm256_set1_ps(1.0F / 255.0F);
    const __m256 q = _mm256_mul_ps(k.v, inverse);
    return Float(_mm256_fmadd_ps(_mm256_fnmadd_ps(q, _mm256_set1_ps(255.0F), k.v), inverse, q));
  }
  static UInt bitWhere(Bool b, std::uint32_t bit) {
    return UInt(_mm256_and_si256(_mm256_castps_si256(b.m), _mm256_set1_epi32(static_cast<int>(bit))));
  }
  static void store(std::uint32_t* p, UInt v) { _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v.v); }
  static Float fma(Float a, Float b, Float c) { return Float(_mm256_fmadd_ps(a.v, b.v, c.v)); }
  static Int roundToInt(Float x) { return Int(_mm256_cvtps_epi32(x.v)); }
  /// row(l)[k] = rows[k] lane l: eight rows at a time transposed (the last eight overlapping the
  /// ones before where there are not eight more), four by two 4x4 transposes, fewer one by one.
  template <int K, class Row> static void storeRows(const Float (&rows)[K], Row row) {
    if constexpr (K >= 8) {
      for (int b = 0; b < K; b += 8) {
        const int start = b + 8 <= K ? b : K - 8;
        __m256 r[8];
        for (int j = 0; j < 8; ++j) r[j] = rows[start + j].v;
        detail::transpose8(r);
        for (int l = 0; l < 8; ++l) _mm256_storeu_ps(row(l) + start, r[l]);
      }
    } else if constexpr (K == 4) {
      const __m256 t0 = _mm256_unpacklo_ps(rows[0].v, rows[1].v), t1 = _mm256_unpackhi_ps(rows[0].v, rows[1].v);
      const __m256 t2 = _mm256_unpacklo_ps(rows[2].v, rows[3].v), t3 = _mm256_unpackhi_ps(rows[2].v, rows[3].v);
      const __m256 r[4] = {
          _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(1, 0, 1, 0)), _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(3, 2, 3, 2)),
          _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(1, 0, 1, 0)), _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(3, 2, 3, 2))};
      for (int l = 0; l < 4; ++l) {
        _mm_storeu_ps(row(l), _mm256_castps256_ps128(r[l]));
        _mm_storeu_ps(row(l + 4), _mm256_extractf128_ps(r[l], 1));
      }
    } else {
      for (int l = 0; l < 8; ++l)
        for (int k = 0; k < K; ++k) row(l)[k] = lane(rows[k], l);
    }
  }
  /// row(l)[0] = a, row(l)[1] = b lane l: interleaved, one 8-byte store a lane.
  template <class Row> static void storePairs(Int a, Int b, Row row) {
    const __m256i lo = _mm256_unpacklo_epi32(a.v, b.v), hi = _mm256_unpackhi_epi32(a.v, b.v); // lanes 0 1 4 5, 2 3 6 7
    alignas(32) std::int64_t pairs[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(pairs), lo);
    _mm256_store_si256(reinterpret_cast<__m256i*>(pairs + 4), hi);
    static constexpr int kLane[8] = {0, 1, 4, 5, 2, 3, 6, 7}; // pairs[j] holds lane kLane[j]
    for (int j = 0; j < 8; ++j) std::memcpy(row(kLane[j]), &pairs[j], sizeof pairs[j]);
  }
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

  // Passes 1 and 2's (visibility.hpp): in pass 1 the lanes as rows of kCols pixels (8, or two rows
  // of 4), row r at p[r].
  static Int loadInt(const std::int32_t* p) { return Int(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p))); }
  static void storeInt(std::int32_t* p, Int v) { _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v.v); }
  static Int laneIndex() { return Int(_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)); }
  static Int compress(Int v, unsigned mask) { return Int(detail::compressLanes(v.v, mask)); }
  static Int maskGather(const std::int32_t* table, Int index, Bool mask) {
    return Int(_mm256_mask_i32gather_epi32(_mm256_setzero_si256(), table, index.v, _mm256_castps_si256(mask.m), 4));
  }
  static Bool andNot(Bool a, Bool b) { return {_mm256_andnot_ps(a.m, b.m)}; }
  /// maxpd returns its second operand when unordered: NaN -> 0.
  static Double clampUnit(Double x) {
    const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
    return {_mm256_min_pd(_mm256_max_pd(x.h[0], zero), one), _mm256_min_pd(_mm256_max_pd(x.h[1], zero), one)};
  }
  static Int roundToInt(Double x) {
    return Int(_mm256_set_m128i(_mm256_cvtpd_epi32(x.h[1]), _mm256_cvtpd_epi32(x.h[0])));
  }
  static unsigned bits(Bool b) { return static_cast<unsigned>(_mm256_movemask_ps(b.m)); }
  template <int kCols> static Int maskLoadRows(std::uint32_t* const (&p)[8 / kCols], Bool mask) {
    const __m256i m = _mm256_castps_si256(mask.m);
    if constexpr (kCols == 8) return Int(_mm256_maskload_epi32(reinterpret_cast<const int*>(p[0]), m));
    return Int(_mm256_set_m128i(_mm_maskload_epi32(reinterpret_cast<const int*>(p[1]), detail::half4i(m, 1)),
                                _mm_maskload_epi32(reinterpret_cast<const int*>(p[0]), detail::half4i(m, 0))));
  }
  template <int kCols> static void maskStoreRows(std::uint32_t* const (&p)[8 / kCols], Bool mask, Int v) {
    const __m256i m = _mm256_castps_si256(mask.m);
    if constexpr (kCols == 8) {
      _mm256_maskstore_epi32(reinterpret_cast<int*>(p[0]), m, v.v);
    } else {
      _mm_maskstore_epi32(reinterpret_cast<int*>(p[0]), detail::half4i(m, 0), detail::half4i(v.v, 0));
      _mm_maskstore_epi32(reinterpret_cast<int*>(p[1]), detail::half4i(m, 1), detail::half4i(v.v, 1));
    }
  }
};

namespace lanes4 {
// Four lanes of triangle setup (setup.hpp): 32-bit floats and ints in SSE registers, their
// 64-bit products and doubles in AVX2 ones.
struct Bool {
  __m128i m;
};
struct Bool64 {
  __m256i m;
};
inline Bool operator||(Bool a, Bool b) { return {_mm_or_si128(a.m, b.m)}; }
inline Bool operator&&(Bool a, Bool b) { return {_mm_and_si128(a.m, b.m)}; }
inline Bool64 operator||(Bool64 a, Bool64 b) { return {_mm256_or_si256(a.m, b.m)}; }
inline Bool64 operator&&(Bool64 a, Bool64 b) { return {_mm256_and_si256(a.m, b.m)}; }
struct Float {
  __m128 v;
};
struct Int {
  __m128i v;
  Int() = default;
  Int(std::int32_t x) : v(_mm_set1_epi32(x)) {} // NOLINT: a constant broadcast
  explicit Int(__m128i x) : v(x) {}
};
inline Int operator+(Int a, Int b) { return Int(_mm_add_epi32(a.v, b.v)); }
inline Int operator-(Int a, Int b) { return Int(_mm_sub_epi32(a.v, b.v)); }
inline Int operator-(Int a) { return Int(_mm_sub_epi32(_mm_setzero_si128(), a.v)); }
inline Int operator*(Int a, Int b) { return Int(_mm_mullo_epi32(a.v, b.v)); } // the low 32 bits
inline Int operator>>(Int a, int n) { return Int(_mm_srai_epi32(a.v, n)); }   // arithmetic
inline Bool operator>(Int a, Int b) { return {_mm_cmpgt_epi32(a.v, b.v)}; }
inline Bool operator<(Int a, Int b) { return {_mm_cmpgt_epi32(b.v, a.v)}; }
inline Bool operator==(Int a, Int b) { return {_mm_cmpeq_epi32(a.v, b.v)}; }
struct Int64 {
  __m256i v;
  Int64() = default;
  Int64(std::int64_t x) : v(_mm256_set1_epi64x(x)) {} // NOLINT: a constant broadcast
  explicit Int64(__m256i x) : v(x) {}
};
inline Int64 operator+(Int64 a, Int64 b) { return Int64(_mm256_add_epi64(a.v, b.v)); }
inline Int64 operator-(Int64 a, Int64 b) { return Int64(_mm256_sub_epi64(a.v, b.v)); }
inline Int64 operator|(Int64 a, Int64 b) { return Int64(_mm256_or_si256(a.v, b.v)); }
inline Int64 operator<<(Int64 a, int n) { return Int64(_mm256_slli_epi64(a.v, n)); }
inline Bool64 operator>(Int64 a, Int64 b) { return {_mm256_cmpgt_epi64(a.v, b.v)}; }
inline Bool64 operator<(Int64 a, Int64 b) { return {_mm256_cmpgt_epi64(b.v, a.v)}; }
inline Bool64 operator==(Int64 a, Int64 b) { return {_mm256_cmpeq_epi64(a.v, b.v)}; }
struct Double {
  __m256d v;
  Double() = default;
  Double(double x) : v(_mm256_set1_pd(x)) {} // NOLINT: a constant broadcast
  explicit Double(__m256d x) : v(x) {}
};
inline Double operator+(Double a, Double b) { return Double(_mm256_add_pd(a.v, b.v)); }
inline Double operator-(Double a, Double b) { return Double(_mm256_sub_pd(a.v, b.v)); }
inline Double operator-(Double a) { return Double(_mm256_xor_pd(a.v, _mm256_set1_pd(-0.0))); }
inline Double operator*(Double a, Double b) { return Double(_mm256_mul_pd(a.v, b.v)); }
inline Double operator/(Double a, Double b) { return Double(_mm256_div_pd(a.v, b.v)); }
inline Bool64 operator>(Double a, Double b) { return {_mm256_castpd_si256(_mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ))}; }
inline Bool64 operator<(Double a, Double b) { return {_mm256_castpd_si256(_mm256_cmp_pd(a.v, b.v, _CMP_LT_OQ))}; }

} // namespace lanes4

/// Four lanes of AVX2, for triangle setup (setup.hpp): what Lanes<1> gives setup, four triangles
/// at a time.
template <> struct Lanes<4> {
  static constexpr int kWidth = 4;
  using Float = lanes4::Float;
  using Int = lanes4::Int;
  using Bool = lanes4::Bool;
  using Int64 = lanes4::Int64;
  using Bool64 = lanes4::Bool64;
  using Double = lanes4::Double;
  using Row64 = __m256i;
  using Row32 = __m128;
  static Int64 widen(Int x) { return Int64(_mm256_cvtepi32_epi64(x.v)); }
  static Double widen(Float x) { return Double(_mm256_cvtps_pd(x.v)); }
  static Float narrow(Double x) { return {_mm256_cvtpd_ps(x.v)}; }
  static Int64 mul32(Int64 a, Int64 b) { return Int64(_mm256_mul_epi32(a.v, b.v)); }
  static Int min(Int x, Int y) { return Int(_mm_min_epi32(x.v, y.v)); }
  static Int max(Int x, Int y) { return Int(_mm_max_epi32(x.v, y.v)); }
  static Int select(Int x, Int y, Bool b) { return Int(_mm_blendv_epi8(x.v, y.v, b.m)); }
  static Int64 select(Int64 x, Int64 y, Bool64 b) { return Int64(_mm256_blendv_epi8(x.v, y.v, b.m)); }
  static Double abs(Double x) { return Double(_mm256_andnot_pd(_mm256_set1_pd(-0.0), x.v)); }
  static unsigned bits(Bool b) { return static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(b.m))); }
  static unsigned bits(Bool64 b) { return static_cast<unsigned>(_mm256_movemask_pd(_mm256_castsi256_pd(b.m))); }
  static double lane(Double v, int l) {
    alignas(32) double x[4];
    _mm256_store_pd(x, v.v);
    return x[l];
  }
  static std::int64_t lane(Int64 v, int l) {
    alignas(32) std::int64_t x[4];
    _mm256_store_si256(reinterpret_cast<__m256i*>(x), v.v);
    return x[l];
  }
  static float lane(Float v, int l) {
    alignas(16) float x[4];
    _mm_store_ps(x, v.v);
    return x[l];
  }
  static Double loadDouble(const double* p) { return Double(_mm256_loadu_pd(p)); }
  static Int64 asInt64(Double x) { return Int64(_mm256_castpd_si256(x.v)); }
  static Int64 pair(Float x, Float y) {
    return Int64(_mm256_castps_si256(_mm256_set_m128(_mm_unpackhi_ps(x.v, y.v), _mm_unpacklo_ps(x.v, y.v))));
  }
  /// out[k] lane l = row(l)[k], four floats of four records.
  template <class Row> static void rows(Row row, Float (&out)[4]) {
    __m128 r0 = _mm_loadu_ps(row(0)), r1 = _mm_loadu_ps(row(1)), r2 = _mm_loadu_ps(row(2)), r3 = _mm_loadu_ps(row(3));
    _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
    out[0] = {r0}, out[1] = {r1}, out[2] = {r2}, out[3] = {r3};
  }
  /// a lane l = row(l)[0], b lane l = row(l)[1].
  template <class Row> static void pairs(Row row, Int& a, Int& b) {
    auto at = [&](int l) { return _mm_loadl_epi64(reinterpret_cast<const __m128i*>(row(l))); };
    const __m128i q01 = _mm_unpacklo_epi32(at(0), at(1)), q23 = _mm_unpacklo_epi32(at(2), at(3));
    a = Int(_mm_unpacklo_epi64(q01, q23)), b = Int(_mm_unpackhi_epi64(q01, q23));
  }
  /// out[l] = (a, b, c, d) lane l.
  /// (lanes_avx2.hpp's transpose4 of doubles: the same moves of 64-bit lanes.)
  static void transpose(Int64 a, Int64 b, Int64 c, Int64 d, Row64 (&out)[4]) {
    __m256d r[4] = {_mm256_castsi256_pd(a.v), _mm256_castsi256_pd(b.v), _mm256_castsi256_pd(c.v),
                    _mm256_castsi256_pd(d.v)};
    detail::transpose4(r);
    for (int l = 0; l < 4; ++l) out[l] = _mm256_castpd_si256(r[l]);
  }
  static void transpose(Float a, Float b, Float c, Float d, Row32 (&out)[4]) {
    _MM_TRANSPOSE4_PS(a.v, b.v, c.v, d.v);
    out[0] = a.v, out[1] = b.v, out[2] = c.v, out[3] = d.v;
  }
  static void transpose(Int a, Int b, Int c, Int d, Row32 (&out)[4]) {
    auto f = [](Int x) { return Float{_mm_castsi128_ps(x.v)}; };
    transpose(f(a), f(b), f(c), f(d), out);
  }
  static void storeRow(void* p, Row64 r) { _mm256_storeu_si256(static_cast<__m256i*>(p), r); }
  static void storeRow(void* p, Row32 r) { _mm_storeu_ps(static_cast<float*>(p), r); }
};
#endif

/// The widest lanes of this build: 8 with AVX2, else 1.
#if defined(NPRT_BUILD_AVX2)
using WidestLanes = Lanes<8>;
#else
using WidestLanes = Lanes<1>;
#endif

} // namespace NPRT_ISA
} // namespace nprt::raster
