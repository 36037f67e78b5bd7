#pragma once
// Hatch texture coordinates by the report's equations (1)-(4): for each face and each of its
// corners a taken as the source, (s, t) = (0, 0) at a and, for every corner v,
//   v~ = (v - a) - ((v - a) . n_a) n_a            (projection onto the tangent plane at a)
//   (s, t) = scale (v~ . T1_a, v~ . T2_a)
// so each face carries three coordinate sets, one per source vertex, passed to the shaders as
// three varyings. `scale` is the number of texture repeats per unit length of the model.

#include "nprt/preprocess/mesh.hpp"

#include <glm/vec2.hpp>

#include <array>
#include <vector>

namespace nprt::preprocess {

/// Per face: coordinate set s (source corner s) at corner c is element [3 c + s].
using FaceHatch = std::array<glm::vec2, 9>;

std::vector<FaceHatch> hatchCoordinates(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                                        const std::vector<glm::vec3>& normals, const std::vector<glm::vec3>& t1,
                                        const std::vector<glm::vec3>& t2, float scale);

} // namespace nprt::preprocess
