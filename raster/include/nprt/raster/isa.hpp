#pragma once
// The instruction set a translation unit compiles the pipeline for. The pipeline's headers (clip,
// setup, rasterize, visibility, draw, round, shader, sampler) are templates and inline functions;
// the CPU backend compiles them twice, for baseline x86-64 and, in shading/src/render_cpu_avx2.cpp,
// for AVX2 + FMA, chosen at run time (simd.hpp). Their code sits in an inline namespace named for
// the instruction set, so the two copies are distinct functions and the linker never mixes them
// (one definition rule); users name them nprt::raster::X either way.

#if defined(NPRT_BUILD_AVX2)
#define NPRT_ISA avx2
#else
#define NPRT_ISA base
#endif

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#endif

namespace nprt::raster {
/// A software prefetch into every cache level that the optimiser cannot drop. GCC 12 at -O2
/// deleted every __builtin_prefetch of the deferred planes' vertices and corner attributes as
/// dead code (none was left in the disassembly; a reduced example loses them at -O2, keeps them
/// at -O3), so the planes waited for each of those cache misses.
inline void prefetchLine(const void* p) {
#if defined(__x86_64__) || defined(__i386__)
  asm volatile("prefetcht0 %0" : : "m"(*static_cast<const char*>(p)));
#else
  __builtin_prefetch(p);
#endif
}
#if defined(__x86_64__) || defined(__i386__)
/// Whether the CPU has PREFETCHW (CPUID 0x80000001, ECX bit 8: AMD's since the K6-2, Intel's since
/// Broadwell; Haswell has AVX2 and not it), read once at start-up.
inline const bool kHasPrefetchW = [] {
  unsigned a = 0, b = 0, c = 0, d = 0;
  return __get_cpuid(0x80000001u, &a, &b, &c, &d) != 0 && (c & (1u << 8)) != 0;
}();
#endif

/// A software prefetch for writing (PREFETCHW: the line fetched in the exclusive state, so a
/// store to it need not wait for its read for ownership); a plain prefetch where the CPU has none.
inline void prefetchLineForWrite(const void* p) {
#if defined(__x86_64__) || defined(__i386__)
  if (kHasPrefetchW)
    asm volatile("prefetchw %0" : : "m"(*static_cast<const char*>(p)));
  else
    prefetchLine(p);
#else
  __builtin_prefetch(p, 1);
#endif
}
} // namespace nprt::raster
