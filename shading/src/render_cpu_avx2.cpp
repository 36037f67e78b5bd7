// The CPU backend compiled for AVX2 + FMA (render_cpu_impl.hpp; isa.hpp explains the two builds).
// Every header whose code must stay baseline (the standard library, glm, TBB, the plain nprt
// headers) is included first, before the target switch: their inline functions are then the same
// in both builds, and only the pipeline's own templates, in namespace avx2, use AVX2. None of
// this runs unless raster::simdActive() found AVX2 and FMA at run time.

#include "nprt/core/parallel.hpp"
#include "nprt/preprocess/curvature.hpp"
#include "nprt/raster/framebuffer.hpp"
#include "nprt/raster/state.hpp"
#include "nprt/raster/stats.hpp"
#include "nprt/raster/texture.hpp"
#include "nprt/raster/trace.hpp"
#include "nprt/shading/scene.hpp"

#include <glm/glm.hpp>

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <type_traits>
#include <vector>

#define NPRT_BUILD_AVX2 1
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#include "render_cpu_impl.hpp"
#pragma GCC pop_options
