#include "nprt/preprocess/hatch_coordinates.hpp"

#include <glm/glm.hpp>

namespace nprt::preprocess {

std::vector<FaceHatch> hatchCoordinates(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                                        const std::vector<glm::vec3>& normals, const std::vector<glm::vec3>& t1,
                                        const std::vector<glm::vec3>& t2, float scale) {
  std::vector<FaceHatch> out(triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const Triangle& tr = triangles[f];
    for (int s = 0; s < 3; ++s) {
      const Index a = tr[s];
      const glm::vec3 n = normals[a];
      for (int c = 0; c < 3; ++c) {
        const glm::vec3 d = positions[tr[c]] - positions[a]; // v_ab, v_ac (zero at a)
        const glm::vec3 tangent = d - glm::dot(d, n) * n;    // eq. (1), (2)
        out[f][3 * c + s] = scale * glm::vec2(glm::dot(tangent, t1[a]), glm::dot(tangent, t2[a])); // eq. (3), (4)
      }
    }
  }
  return out;
}

} // namespace nprt::preprocess
