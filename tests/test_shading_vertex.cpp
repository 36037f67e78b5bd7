// The styles' vertex functions over eight lanes (style_math_wide.hpp), which the CPU backend's
// AVX2 build runs eight vertices at a time (render_cpu_impl.hpp, vertex8), against the same
// functions one vertex at a time (style_math.hpp), both compiled here for AVX2 as that build
// compiles them (render_cpu_avx2.cpp): for random attributes and uniforms, gl_Position
// (mvp * vec4(position, 1)) and every varying of every style have the same bits in every lane.

#include "nprt/core/random.hpp"
#include "nprt/raster/framebuffer.hpp"
#include "nprt/raster/state.hpp"
#include "nprt/raster/texture.hpp"
#include "nprt/shading/styles.hpp"

#include <glm/glm.hpp>

#include <catch2/catch.hpp>

#include <immintrin.h>

// Every header whose code must stay baseline first, as render_cpu_avx2.cpp includes them.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <vector>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define NPRT_BUILD_AVX2 1
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#include "../shading/src/style_math.hpp"
#include "../shading/src/style_math_wide.hpp"
namespace {
using namespace nprt;
using namespace nprt::shading;

struct Inputs {
  glsl::Attributes a[8];
  glsl::Uniforms u;
  glm::mat4 mvp;
};

/// Eight lanes' attributes as the wide struct's [member][lane] floats (both structs are floats only).
glsl8::Attributes lanesOf(const glsl::Attributes (&a)[8]) {
  constexpr int kFloats = sizeof(glsl::Attributes) / sizeof(float);
  static_assert(sizeof(glsl8::Attributes) == 8 * sizeof(glsl::Attributes));
  alignas(32) float f[kFloats][8];
  for (int l = 0; l < 8; ++l) {
    float x[kFloats];
    std::memcpy(x, &a[l], sizeof x);
    for (int k = 0; k < kFloats; ++k) f[k][l] = x[k];
  }
  glsl8::Attributes w;
  std::memcpy(&w, f, sizeof w);
  return w;
}

/// Lanes of one vertex function that differ from the scalar one's bits (a bit mask), and of
/// mvp * vec4(position, 1).
template <class V, V (*Scalar)(glsl::Attributes, glsl::Uniforms), class W,
          W (*Wide)(glsl8::Attributes, glsl8::Uniforms)>
unsigned differingLanes(const Inputs& in) {
  static_assert(sizeof(W) == 8 * sizeof(V));
  const glsl8::Uniforms wu{in.u.modelView, in.u.normalMatrix, in.u.lightEye,
                           in.u.diffuse,   in.u.tamScale,     in.u.paperAbove};
  const glsl8::Attributes wa = lanesOf(in.a);
  const W wv = Wide(wa, wu);
  const glsl8::Vec4 clip = in.mvp * glsl8::Vec4(wa.position, glsl8::Float(1.0F));
  alignas(32) float varyings[sizeof(V) / sizeof(float)][8], position[4][8];
  std::memcpy(varyings, &wv, sizeof varyings);
  _mm256_store_ps(position[0], clip.x.v), _mm256_store_ps(position[1], clip.y.v);
  _mm256_store_ps(position[2], clip.z.v), _mm256_store_ps(position[3], clip.w.v);
  unsigned differ = 0;
  for (int l = 0; l < 8; ++l) {
    const V v = Scalar(in.a[l], in.u);
    float x[sizeof(V) / sizeof(float)];
    std::memcpy(x, &v, sizeof x);
    for (std::size_t k = 0; k < sizeof(V) / sizeof(float); ++k)
      if (std::memcmp(&x[k], &varyings[k][l], sizeof(float)) != 0) differ |= 1u << l;
    const glm::vec4 p = in.mvp * glm::vec4(in.a[l].position, 1.0F);
    for (int k = 0; k < 4; ++k)
      if (std::memcmp(&p[k], &position[k][l], sizeof(float)) != 0) differ |= 1u << l;
  }
  return differ;
}

/// The same for every style's vertex function (styles.hpp's table).
unsigned differingLanesAnyStyle(const Inputs& in) {
  unsigned differ = 0;
#define NPRT_STYLE_CHECK(e, name, varyings, vertex, fragment, flags)                                                   \
  differ |= differingLanes<glsl::varyings, glsl::vertex##Vertex, glsl8::varyings, glsl8::vertex##Vertex>(in);
  NPRT_STYLES(NPRT_STYLE_CHECK)
#undef NPRT_STYLE_CHECK
  return differ;
}
} // namespace
#pragma GCC pop_options
#define NPRT_TEST_WIDE_VERTEX 1
#endif

#if defined(NPRT_TEST_WIDE_VERTEX)
TEST_CASE("Vertex functions over eight lanes: every style's varyings and gl_Position, the bits of one lane at a time",
          "[shading][simd]") {
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
    WARN("no AVX2 and FMA here: the wide vertex stage does not run on this CPU, nothing to compare");
    return;
  }
  nprt::SplitMix64 rng(20261222);
  auto value = [&](double range) { return static_cast<float>(rng.uniform(-range, range)); };
  for (int trial = 0; trial < 20000; ++trial) {
    Inputs in;
    // Magnitudes from 1e-3 to 1e3 per trial, so that sums round differently in every order.
    const double range = std::pow(10.0, rng.uniform(-3.0, 3.0));
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) in.u.modelView[c][r] = value(range), in.mvp[c][r] = value(range);
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) in.u.normalMatrix[c][r] = value(range);
    in.u.lightEye = {value(range), value(range), value(range)};
    in.u.diffuse = {value(1), value(1), value(1)};
    in.u.tamScale = 256;
    in.u.paperAbove = 0.75F;
    for (nprt::shading::glsl::Attributes& a : in.a) {
      a.position = {value(range), value(range), value(range)};
      a.normal = {value(1), value(1), value(1)};
      a.hatch0 = {value(range), value(range)}, a.hatch1 = {value(range), value(range)};
      a.hatch2 = {value(range), value(range)};
      a.curvature = value(1);
      a.corner = {value(1), value(1), value(1)};
    }
    INFO("trial " << trial);
    REQUIRE(differingLanesAnyStyle(in) == 0u);
  }
}
#endif
