#include "nprt/preprocess/mesh.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>

namespace nprt::preprocess {

Box boundingBox(const std::vector<glm::vec3>& positions) {
  if (positions.empty()) return {};
  Box b{positions[0], positions[0]};
  for (const glm::vec3& p : positions) {
    b.min = glm::min(b.min, p);
    b.max = glm::max(b.max, p);
  }
  return b;
}

Normalisation unitSphereNormalisation(const std::vector<glm::vec3>& positions) {
  const Box b = boundingBox(positions);
  Normalisation n;
  n.centre = 0.5F * (b.min + b.max);
  double r2 = 0;
  for (const glm::vec3& p : positions) r2 = std::max(r2, glm::dot(glm::dvec3(p - n.centre), glm::dvec3(p - n.centre)));
  n.scale = r2 > 0 ? static_cast<float>(1.0 / std::sqrt(r2)) : 1.0F;
  return n;
}

std::vector<glm::vec3> applyNormalisation(const std::vector<glm::vec3>& positions, const Normalisation& n) {
  std::vector<glm::vec3> out(positions.size());
  std::transform(positions.begin(), positions.end(), out.begin(),
                 [&](const glm::vec3& p) { return (p - n.centre) * n.scale; });
  return out;
}

} // namespace nprt::preprocess
