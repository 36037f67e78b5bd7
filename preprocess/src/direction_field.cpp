#include "nprt/preprocess/direction_field.hpp"

#include "nprt/core/parallel.hpp"
#include "one_rings.hpp"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>

namespace nprt::preprocess {

void smoothPrincipalDirections(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                               Curvature& c, int iterations, float fidelity) {
  const std::size_t n = positions.size();
  if (n == 0 || iterations <= 0) return;
  const OneRings rings(n, triangles);
  // Each vertex's fixed tangent frame: its own estimate's (t1, normal x t1).
  std::vector<glm::vec3> e1(n), e2(n);
  std::vector<float> weight(n);
  for (std::size_t v = 0; v < n; ++v) {
    const glm::vec3 nv = c.normal[v];
    glm::vec3 t = c.t1[v] - glm::dot(c.t1[v], nv) * nv;
    const bool ok = c.valid[v] && glm::dot(t, t) > 1e-12F && std::isfinite(c.k1[v] - c.k2[v]);
    if (!ok) { // any tangent: an invalid vertex has no direction of its own
      const glm::vec3 a = std::abs(nv.x) < 0.9F ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
      t = glm::cross(nv, a);
    }
    e1[v] = glm::normalize(t);
    e2[v] = glm::cross(nv, e1[v]);
    weight[v] = ok ? std::abs(c.k1[v] - c.k2[v]) : -1.0F;
  }
  // A floor of a tenth of the mean anisotropy: inside a wide umbilic region the directions then
  // average among themselves instead of keeping their noise.
  double total = 0;
  std::size_t valid = 0;
  for (float w : weight)
    if (w >= 0) total += w, ++valid;
  float floor = valid ? static_cast<float>(0.1 * total / static_cast<double>(valid)) : 0.0F;
  if (!(floor > 0.0F)) floor = 1.0F; // umbilic everywhere (a sphere, a plane): equal weights
  for (float& w : weight) w = w >= 0 ? w + floor : 0.0F;
  std::vector<glm::vec3> dir = e1, next(n);
  for (int it = 0; it < iterations; ++it) {
    parallel::forEach<std::size_t>(0, n, [&](std::size_t v) {
      const std::size_t b = rings.start[v], e = rings.start[v + 1];
      // Its own estimate (angle 0 in its frame, doubled: (1, 0)) and its current direction (a
      // damped iteration: plain Jacobi averaging would keep the mesh's checkerboard modes).
      const double cx = glm::dot(dir[v], e1[v]), cy = glm::dot(dir[v], e2[v]);
      double zx = weight[v] * (static_cast<double>(fidelity) + (cx * cx - cy * cy)), zy = weight[v] * 2 * cx * cy;
      for (std::size_t k = b; k < e; ++k) {
        const Index j = rings.at[k];
        const glm::vec3 d = dir[j];
        const double x = glm::dot(d, e1[v]), y = glm::dot(d, e2[v]); // projected into v's plane
        // (x + iy)^2 = |d'|^2 e^{2 i phi}: the doubled angle, weighted by how much of d lies in the plane.
        zx += weight[j] * (x * x - y * y), zy += weight[j] * (2 * x * y);
      }
      if (zx * zx + zy * zy < 1e-30) {
        next[v] = dir[v];
        return;
      }
      const double theta = 0.5 * std::atan2(zy, zx);
      next[v] =
          glm::normalize(static_cast<float>(std::cos(theta)) * e1[v] + static_cast<float>(std::sin(theta)) * e2[v]);
    });
    std::swap(dir, next);
  }
  for (std::size_t v = 0; v < n; ++v) {
    c.t1[v] = dir[v];
    c.t2[v] = glm::cross(c.normal[v], dir[v]);
  }
}

} // namespace nprt::preprocess
