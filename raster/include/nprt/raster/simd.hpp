#pragma once
// Which copy of the pipeline runs (isa.hpp): the AVX2 + FMA one where the CPU has both, unless
// the environment says NPRT_SIMD=off or setSimdEnabled(false) was called. Both give the same bits
// (every float operation is the same, in the same order); the ctest hash checks run both.

#include <string_view>

namespace nprt::raster {

/// True when the AVX2 path will run: the CPU supports AVX2 and FMA, and SIMD is enabled.
bool simdActive();
/// Enables or disables the SIMD path for this process (tests, `nprt --simd off`).
void setSimdEnabled(bool enabled);
/// The switch setSimdEnabled sets (its start: NPRT_SIMD).
bool simdEnabled();
/// "avx2" or "scalar": what simdActive() chooses, for reports.
std::string_view simdName();

} // namespace nprt::raster
