// What the ray-casting headers declare that casts no rays, for the code that links no Embree:
// windowSpaceVertices (embree_visibility.hpp), the vertices as the rasterizer places them, which
// the mismatch classification (explain.hpp) needs, and a drawn path's length (line_drawing.hpp).

#include "nprt/reference/embree_visibility.hpp"
#include "nprt/reference/line_drawing.hpp"

#include "nprt/raster/setup.hpp"

#include <glm/glm.hpp>

#include <limits>

namespace nprt::reference {

std::vector<glm::vec3> windowSpaceVertices(const shading::Scene& s) {
  const glm::mat4 mvp = s.camera.projection * s.camera.view; // as the CPU vertex stage computes it
  const raster::Viewport vp{0, 0, s.width, s.height};
  std::vector<glm::vec3> out(s.positions.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const glm::vec4 c = mvp * glm::vec4(s.positions[i], 1.0F);
    if (!(c.w > 0.0F)) {
      out[i] = glm::vec3(std::numeric_limits<float>::quiet_NaN());
      continue;
    }
    const raster::WindowVertex w = raster::toWindow(c, vp);
    out[i] = {static_cast<float>(raster::snap(w.x)) / raster::kFixedOne + 0.5F,
              static_cast<float>(raster::snap(w.y)) / raster::kFixedOne + 0.5F, w.z};
  }
  return out;
}

double DrawnPath::length() const {
  double l = 0;
  for (std::size_t i = 1; i < points.size(); ++i) l += glm::length(points[i] - points[i - 1]);
  if (closed && points.size() > 2) l += glm::length(points.front() - points.back());
  return l;
}

} // namespace nprt::reference
