#pragma once
// glsl/styles.glsl compiled as C++: the CPU backend runs the very source the GL backend runs.

#include <glm/glm.hpp>

namespace nprt::shading::glsl {
using namespace glm;
using uint = unsigned int;
#include "../glsl/styles.glsl"
} // namespace nprt::shading::glsl
