#pragma once
// glsl/styles.glsl compiled as C++, one fragment at a time: the CPU backend runs the very source
// the GL backend runs. GLSL's built-in types and functions are glm's; sampler3D and texture() are
// raster's samplers with GL's semantics. Everything has internal linkage: the AVX2 translation
// unit (render_cpu_avx2.cpp) compiles its own copy, and the two never meet at link time.

#include "nprt/raster/sample_linear3d.hpp"
#include "nprt/raster/sample_linear_array.hpp"
#include "nprt/raster/texture.hpp"

#include <glm/glm.hpp>

#include <optional>

namespace nprt::shading::glsl {
namespace {
using namespace glm;
using uint = unsigned int;

/// A sampler3D uniform: the texture and its sampler state, and the specialised filter where it
/// applies (sample_linear3d.hpp). Only non-mipmapped filtering with equal minification and
/// magnification filters, where the level of detail cannot change the result.
struct sampler3D {
  const raster::Texture* texture = nullptr;
  raster::Sampler sampler;
  std::optional<raster::LinearSampler3D> linear;

  sampler3D() = default;
  sampler3D(const raster::Texture* t, const raster::Sampler& s)
      : texture(t), sampler(s), linear(t ? raster::LinearSampler3D::of(*t, s) : std::nullopt) {}
};

vec4 texture(const sampler3D& s, vec3 str) {
  if (s.linear) return s.linear->sample(str);
  return raster::sampleLevel(*s.texture, s.sampler, 0, s.sampler.magFilter == raster::Filter::Linear, str);
}

/// A sampler2DArray uniform: the texture and its sampler state (the tonal art map's), and the
/// specialised filter where it applies (sample_linear_array.hpp).
struct sampler2DArray {
  const raster::Texture* texture = nullptr;
  raster::Sampler sampler;
  std::optional<raster::LinearSamplerArray> linear;

  sampler2DArray() = default;
  sampler2DArray(const raster::Texture* t, const raster::Sampler& s)
      : texture(t), sampler(s), linear(t ? raster::LinearSamplerArray::of(*t, s) : std::nullopt) {}
};

/// textureLod() with GL's semantics for any level of detail (texture.hpp's textureLod).
vec4 textureLod(const sampler2DArray& s, vec3 str, float lod) {
  if (s.linear) return s.linear->sampleLod(str, lod);
  return raster::textureLod(*s.texture, s.sampler, str, lod);
}

// GLSL passes every argument by value, and so does this C++; the unused parameters of a style's
// signature are the table's (styles.hpp), not a mistake.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include "../glsl/styles.glsl"
#pragma GCC diagnostic pop
} // namespace
} // namespace nprt::shading::glsl
