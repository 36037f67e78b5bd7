#pragma once
// Round to nearest, ties to even, as the hardware does it (cvtss2si / cvtsd2si under the default
// MXCSR), the conversion llvmpipe uses for snapping and for unorm output. std::nearbyint is a
// library call on baseline x86-64 (roundss needs SSE4.1), too slow for every pixel.

#include <cmath>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace nprt::raster {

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

} // namespace nprt::raster
