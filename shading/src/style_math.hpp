#pragma once
// glsl/styles.glsl compiled as C++: the CPU backend runs the very source the GL backend runs.
// GLSL's built-in types and functions are glm's; sampler3D and texture() are raster's sampler with
// GL's semantics.

#include "nprt/raster/texture.hpp"

#include <glm/glm.hpp>

namespace nprt::shading::glsl {
using namespace glm;
using uint = unsigned int;

/// A sampler3D uniform: the texture and its sampler state. Only non-mipmapped filtering with equal
/// minification and magnification filters, where the level of detail cannot change the result.
struct sampler3D {
  const raster::Texture* texture = nullptr;
  raster::Sampler sampler;
};
inline vec4 texture(const sampler3D& s, vec3 str) {
  return raster::sampleLevel(*s.texture, s.sampler, 0, s.sampler.magFilter == raster::Filter::Linear, str);
}

// Internal linkage: every translation unit that includes this gets its own copy (GLSL functions
// cannot be marked inline). GLSL passes every argument by value, and so does this C++; the
// unused parameters of a style's signature are the table's (styles.hpp), not a mistake.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wunused-parameter"
namespace {
#include "../glsl/styles.glsl"
} // namespace
#pragma GCC diagnostic pop
} // namespace nprt::shading::glsl
