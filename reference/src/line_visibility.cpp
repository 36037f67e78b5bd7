#include "nprt/reference/line_visibility.hpp"

#include "nprt/reference/embree_visibility.hpp"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>

namespace nprt::reference {

float lineTolerance(const shading::Scene& s, preprocess::LineType type, float tolerance) {
  const float feature = s.lineSource ? s.lineSource->featureSize : 0.0F;
  return preprocess::throughFaces(type) ? std::max(tolerance, 1.5F * feature) : tolerance;
}

LineVisibilityStats applyEmbreeLineVisibility(shading::Scene& s, float tolerance) {
  if (s.linePoints.empty()) return {};
  const EmbreeScene embree(s.positions, s.indices);
  return applyEmbreeLineVisibility(s, embree, tolerance);
}

LineVisibilityStats applyEmbreeLineVisibility(shading::Scene& s, const EmbreeScene& embree, float tolerance) {
  LineVisibilityStats st;
  if (s.linePoints.empty()) return st;
  const glm::mat4 mvp = s.camera.projection * s.camera.view;
  auto window = [&](glm::vec3 p) {
    const glm::vec4 c = mvp * glm::vec4(p, 1.0F);
    return glm::vec2(c.x / c.w * 0.5F * s.width, c.y / c.w * 0.5F * s.height);
  };
  // Every piece's midpoint and its ray towards the eye, in one batch.
  std::vector<glm::vec3> from, to;
  std::vector<std::size_t> firstPiece;
  for (std::size_t i = 0; i + 1 < s.linePoints.size(); i += 2) {
    const glm::vec3 a = s.linePoints[i], b = s.linePoints[i + 1];
    const float len = glm::length(window(b) - window(a));
    const int n = std::max(1, static_cast<int>(std::ceil(std::isfinite(len) ? 2.0F * len : 1.0F)));
    firstPiece.push_back(from.size());
    const float tol = i / 2 < s.lineSegments.size() && s.lineSegments.points.size() == s.linePoints.size()
                          ? lineTolerance(s, s.lineSegments.types[i / 2], tolerance)
                          : tolerance;
    for (int k = 0; k < n; ++k) {
      const glm::vec3 m = a + (static_cast<float>(k) + 0.5F) / static_cast<float>(n) * (b - a);
      const glm::vec3 dir = glm::normalize(s.camera.viewpoint().from(m));
      from.push_back(m + tol * dir);
      to.push_back(towardsViewer(s.camera, m));
    }
  }
  firstPiece.push_back(from.size());
  std::vector<std::uint32_t> hits;
  embree.firstHits(from, to, hits);

  std::vector<glm::vec3> visible;
  for (std::size_t seg = 0; seg + 1 < firstPiece.size(); ++seg) {
    const glm::vec3 a = s.linePoints[2 * seg], b = s.linePoints[2 * seg + 1];
    const std::size_t n = firstPiece[seg + 1] - firstPiece[seg];
    std::size_t k = 0;
    while (k < n) {
      if (hits[firstPiece[seg] + k] != raster::kNoPrimitive) {
        ++k;
        continue;
      }
      const std::size_t start = k;
      while (k < n && hits[firstPiece[seg] + k] == raster::kNoPrimitive) ++k;
      visible.push_back(a + static_cast<float>(start) / static_cast<float>(n) * (b - a));
      visible.push_back(a + static_cast<float>(k) / static_cast<float>(n) * (b - a));
      st.visiblePieces += k - start;
    }
    st.pieces += n;
    ++st.segments;
  }
  s.linePoints = std::move(visible);
  s.lineState.depthTest = false;
  return st;
}

} // namespace nprt::reference
