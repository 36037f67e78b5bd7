#pragma once
// Round to nearest, ties to even, as the hardware does it (cvtss2si / cvtsd2si under the default
// MXCSR), the conversion llvmpipe uses for snapping and for unorm output. std::nearbyint is a
// library call on baseline x86-64 (roundss needs SSE4.1), too slow for every pixel.

#include "nprt/raster/isa.hpp"
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(NPRT_BUILD_AVX2)
#include <immintrin.h>
#endif

namespace nprt::raster {
inline namespace NPRT_ISA {

inline std::int32_t roundToInt(float x) {
#if defined(__SSE2__)
  return _mm_cvtss_si32(_mm_set_ss(x));
#else
  return static_cast<std::int32_t>(std::nearbyint(x));
#endif
}

inline std::int64_t roundToInt64(double x) {
#if defined(__SSE2__) && defined(__x86_64__)
  return _mm_cvtsd_si64(_mm_set_sd(x));
#else
  return static_cast<std::int64_t>(std::nearbyint(x));
#endif
}

/// Fused multiply-add in float, correctly rounded, without a library call: the product of two
/// floats is exact in double; the sum is rounded to odd in double (Boldo & Melquiond 2008,
/// "Emulation of FMA and correctly rounded sums"), so the final rounding to float is correct.
/// std::fmaf is a slow libm routine on baseline x86-64 (no FMA instructions).
inline float fusedMultiplyAdd(float a, float b, float c) {
#if defined(NPRT_BUILD_AVX2)
  // The AVX2 + FMA build (isa.hpp): the instruction. Its `#pragma GCC target` defines no __FMA__
  // (GCC 12, C++), so the test below would leave this build the emulation.
  return _mm_cvtss_f32(_mm_fmadd_ss(_mm_set_ss(a), _mm_set_ss(b), _mm_set_ss(c)));
#elif defined(__FMA__)
  return std::fma(a, b, c);
#else
  const double p = static_cast<double>(a) * static_cast<double>(b); // exact: 48 significant bits
  const double cd = c;
  const double s = p + cd;
  // TwoSum: the exact error of s = p + c.
  const double bp = s - cd;
  const double e = (p - bp) + (cd - (s - bp));
  if (e == 0.0 || !std::isfinite(s)) return static_cast<float>(s);
  std::uint64_t bits;
  std::memcpy(&bits, &s, sizeof bits);
  if ((bits & 1u) == 0) {                            // s even: step to the odd neighbour on the side of the exact value
    bits = (e > 0) == (s > 0) ? bits + 1 : bits - 1; // away from or towards zero (s != 0 here)
    double odd;
    std::memcpy(&odd, &bits, sizeof odd);
    return static_cast<float>(odd);
  }
  return static_cast<float>(s);
#endif
}

} // namespace NPRT_ISA
} // namespace nprt::raster
