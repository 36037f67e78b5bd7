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
