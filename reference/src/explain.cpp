#include "nprt/reference/explain.hpp"

#include <glm/glm.hpp>

#include "nprt/raster/framebuffer.hpp"

#include <cmath>
#include <limits>

namespace nprt::reference {

namespace {
struct WindowTriangle {
  bool valid = false; ///< all three vertices in front of the eye
  glm::dvec3 p[3];    ///< window x, y, depth
};

WindowTriangle project(const std::vector<glm::vec3>& window, const std::vector<std::uint32_t>& indices,
                       std::uint32_t id) {
  WindowTriangle t;
  if (id == raster::kNoPrimitive || 3 * std::size_t{id} + 2 >= indices.size()) return t;
  for (int k = 0; k < 3; ++k) {
    t.p[k] = glm::dvec3(window[indices[3 * std::size_t{id} + k]]);
    if (!std::isfinite(t.p[k].x)) return t;
  }
  t.valid = true;
  return t;
}

// Distance from q to the triangle's nearest edge, whether q is inside, depth at q and the depth
// gradient's largest component (per pixel).
void measure(const WindowTriangle& t, glm::dvec2 q, double& edgeDist, bool& inside, double& depth, double& slope) {
  edgeDist = std::numeric_limits<double>::infinity();
  const glm::dvec2 a(t.p[0]), b(t.p[1]), c(t.p[2]);
  const double area = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
  int positive = 0, negative = 0;
  double l[3];
  for (int k = 0; k < 3; ++k) {
    const glm::dvec2 u(t.p[k]), v(t.p[(k + 1) % 3]);
    const double e = (v.x - u.x) * (q.y - u.y) - (v.y - u.y) * (q.x - u.x);
    const double len = glm::length(v - u);
    if (len > 0) edgeDist = std::min(edgeDist, std::abs(e) / len);
    positive += e > 0, negative += e < 0;
    l[(k + 2) % 3] = area != 0 ? e / area : 0; // barycentric of the opposite vertex
  }
  inside = positive == 3 || negative == 3;
  depth = l[0] * t.p[0].z + l[1] * t.p[1].z + l[2] * t.p[2].z;
  const double dz1 = t.p[1].z - t.p[0].z, dz2 = t.p[2].z - t.p[0].z;
  const double ex1 = b.x - a.x, ey1 = b.y - a.y, ex2 = c.x - a.x, ey2 = c.y - a.y;
  slope = area != 0 ? std::max(std::abs((dz1 * ey2 - dz2 * ey1) / area), std::abs((dz2 * ex1 - dz1 * ex2) / area)) : 0;
}
} // namespace

Mismatch explainPixel(const std::vector<glm::vec3>& window, const std::vector<std::uint32_t>& indices, int x, int y,
                      std::uint32_t idA, std::uint32_t idB, double edgeTol, double depthTol) {
  const glm::dvec2 q(x + 0.5, y + 0.5);
  const WindowTriangle ta = project(window, indices, idA), tb = project(window, indices, idB);
  double ea = 1e300, eb = 1e300, za = 0, zb = 0, sa = 0, sb = 0;
  bool ia = false, ib = false;
  if (ta.valid) measure(ta, q, ea, ia, za, sa);
  if (tb.valid) measure(tb, q, eb, ib, zb, sb);
  if (std::min(ea, eb) < edgeTol) return Mismatch::Edge;
  // The rasterizer's depth planes use the unsnapped vertices: up to sqrt(2)/512 px away, so its
  // depths differ from these by up to that times the slope.
  const double tol = depthTol + (sa + sb) * 0.003;
  if (ta.valid && tb.valid && ia && ib && std::abs(za - zb) < tol) return Mismatch::DepthTie;
  return Mismatch::Unexplained;
}

const char* mismatchName(Mismatch m) {
  switch (m) {
  case Mismatch::Edge: return "edge";
  case Mismatch::DepthTie: return "depth-tie";
  case Mismatch::Line: return "line";
  case Mismatch::Unexplained: break;
  }
  return "unexplained";
}

std::vector<PixelMismatch> classifyMismatches(const std::vector<glm::vec3>& window,
                                              const std::vector<std::uint32_t>& indices, const raster::Framebuffer& a,
                                              const raster::Framebuffer& b, double edgeTol, double depthTol,
                                              const raster::Framebuffer* lines, int lineWidthPx) {
  // b's pixel (x, y) is a line the lines alone draw within lineWidthPx of it: its id and colour there.
  auto lineBeside = [&](int x, int y) {
    const std::uint32_t id = b.primitiveId(x, y);
    if (id == raster::kNoPrimitive) return false;
    for (int dy = -lineWidthPx; dy <= lineWidthPx; ++dy)
      for (int dx = -lineWidthPx; dx <= lineWidthPx; ++dx) {
        const int u = x + dx, v = y + dy;
        if (u >= 0 && v >= 0 && u < lines->width() && v < lines->height() && lines->primitiveId(u, v) == id &&
            lines->colour(u, v) == b.colour(x, y))
          return true;
      }
    return false;
  };
  std::vector<PixelMismatch> out;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const std::uint32_t ia = a.primitiveId(x, y), ib = b.primitiveId(x, y);
      if (ia == ib) continue;
      const bool line = lines && (lines->primitiveId(x, y) != raster::kNoPrimitive || lineBeside(x, y));
      out.push_back(
          {x, y, ia, ib, line ? Mismatch::Line : explainPixel(window, indices, x, y, ia, ib, edgeTol, depthTol)});
    }
  return out;
}

MismatchCounts explainMismatches(const std::vector<glm::vec3>& window, const std::vector<std::uint32_t>& indices,
                                 const raster::Framebuffer& a, const raster::Framebuffer& b, double edgeTol,
                                 double depthTol) {
  MismatchCounts m;
  for (const PixelMismatch& p : classifyMismatches(window, indices, a, b, edgeTol, depthTol)) switch (p.why) {
    case Mismatch::Edge: ++m.edge; break;
    case Mismatch::DepthTie: ++m.depthTie; break;
    case Mismatch::Line: ++m.line; break;
    case Mismatch::Unexplained: ++m.unexplained; break;
    }
  return m;
}

} // namespace nprt::reference
