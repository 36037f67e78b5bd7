#include "nprt/preprocess/normals.hpp"

#include "nprt/core/error.hpp"
#include "nprt/preprocess/geometry.hpp"

#include <glm/geometric.hpp>

#include <cmath>
#include <string>

namespace nprt::preprocess {

NormalWeighting parseNormalWeighting(std::string_view name) {
  if (name == "area") return NormalWeighting::Area;
  if (name == "angle") return NormalWeighting::Angle;
  if (name == "max1999") return NormalWeighting::Max1999;
  throw Error("expected a normal weighting area, angle or max1999, found '" + std::string(name) + "'");
}

const char* normalWeightingName(NormalWeighting w) {
  return w == NormalWeighting::Area ? "area" : w == NormalWeighting::Angle ? "angle" : "max1999";
}

std::vector<glm::vec3> vertexNormals(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                                     NormalWeighting weighting) {
  // The area-weighted sum is also every weighting's fallback; for Area itself it is the result.
  const bool needFallback = weighting != NormalWeighting::Area;
  std::vector<glm::dvec3> sum(positions.size(), glm::dvec3(0.0)),
      area(needFallback ? positions.size() : 0, glm::dvec3(0.0));
  for (const Triangle& t : triangles) {
    const glm::dvec3 p[3] = {glm::dvec3(positions[t[0]]), glm::dvec3(positions[t[1]]), glm::dvec3(positions[t[2]])};
    const glm::dvec3 faceCross = preprocess::faceCross(positions, t);
    if (!needFallback) {
      for (int k = 0; k < 3; ++k) sum[t[k]] += faceCross;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 e1 = p[(k + 1) % 3] - p[k], e2 = p[(k + 2) % 3] - p[k];
      area[t[k]] += faceCross;
      const double l1 = glm::dot(e1, e1), l2 = glm::dot(e2, e2);
      switch (weighting) {
      case NormalWeighting::Area: sum[t[k]] += faceCross; break;
      case NormalWeighting::Angle: {
        const double len = glm::length(faceCross);
        if (len > 0 && l1 > 0 && l2 > 0) {
          sum[t[k]] += faceCross * (angleBetween(e1, e2) / len);
        }
        break;
      }
      case NormalWeighting::Max1999:
        if (l1 > 0 && l2 > 0) sum[t[k]] += glm::cross(e1, e2) / (l1 * l2);
        break;
      }
    }
  }
  std::vector<glm::vec3> n(positions.size());
  for (std::size_t v = 0; v < n.size(); ++v) {
    glm::dvec3 s = sum[v];
    if (needFallback && (!(glm::dot(s, s) > 0) || !std::isfinite(glm::dot(s, s)))) s = area[v];
    n[v] = glm::dot(s, s) > 0 ? glm::vec3(glm::normalize(s)) : glm::vec3(0, 0, 1);
  }
  return n;
}

} // namespace nprt::preprocess
