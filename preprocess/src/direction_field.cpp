#include "nprt/preprocess/direction_field.hpp"

#include "connection_laplacian.hpp"
#include "nprt/core/parallel.hpp"
#include "one_rings.hpp"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <complex>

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

namespace nprt::preprocess {

void globalPrincipalDirections(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                               Curvature& c, float length) {
  const std::size_t n = positions.size();
  if (n == 0) return;
  // Each vertex's frame: its own estimate's (t1, normal x t1), any tangent where invalid.
  std::vector<glm::dvec3> e1(n), e2(n), nv(n);
  std::vector<double> aniso(n, 0.0), area(n, 0.0);
  double total = 0;
  std::size_t valid = 0;
  for (std::size_t v = 0; v < n; ++v) {
    nv[v] = glm::dvec3(c.normal[v]);
    glm::dvec3 t = glm::dvec3(c.t1[v]) - glm::dot(glm::dvec3(c.t1[v]), nv[v]) * nv[v];
    const bool ok = c.valid[v] && glm::dot(t, t) > 1e-24 && std::isfinite(c.k1[v] - c.k2[v]);
    if (!ok) t = glm::cross(nv[v], std::abs(nv[v].x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0));
    e1[v] = glm::normalize(t);
    e2[v] = glm::cross(nv[v], e1[v]);
    if (ok) aniso[v] = std::abs(static_cast<double>(c.k1[v]) - c.k2[v]), total += aniso[v], ++valid;
  }
  const double mean = valid && total > 0 ? total / static_cast<double>(valid) : 1.0;
  // Cotangent weights per edge (both triangles' halves), vertex areas (a third of each face's);
  // the energy as a connection Laplacian (connection_laplacian.hpp). Each face's terms are made
  // in parallel, in its three slots (weight 0: none), then kept in face order; the areas summed
  // in face order.
  std::vector<ConnectionTerm> slots(3 * triangles.size());
  std::vector<double> faceArea(triangles.size());
  auto angleIn = [&](std::size_t v, const glm::dvec3& d) { return std::atan2(glm::dot(d, e2[v]), glm::dot(d, e1[v])); };
  parallel::forEach<std::size_t>(0, triangles.size(), [&](std::size_t f) {
    const Triangle& t = triangles[f];
    const glm::dvec3 p[3] = {glm::dvec3(positions[t[0]]), glm::dvec3(positions[t[1]]), glm::dvec3(positions[t[2]])};
    const double a = faceArea[f] = 0.5 * glm::length(glm::cross(p[1] - p[0], p[2] - p[0]));
    for (int k = 0; k < 3; ++k) {
      ConnectionTerm& term = slots[3 * f + static_cast<std::size_t>(k)];
      term.w = 0;
      if (!(a > 0)) continue;
      // The edge opposite corner k, between i and j; half the cotangent of the angle at k.
      const Index i = t[(k + 1) % 3], j = t[(k + 2) % 3];
      const glm::dvec3 u = p[(k + 1) % 3] - p[k], w = p[(k + 2) % 3] - p[k];
      const double cot = glm::dot(u, w) / glm::length(glm::cross(u, w));
      const double wij = std::max(0.5 * cot, 0.0);
      if (wij == 0) continue;
      const glm::dvec3 e = glm::dvec3(positions[j]) - glm::dvec3(positions[i]);
      const double phi = angleIn(i, e) - angleIn(j, e); // transport from j's frame to i's
      term = {i, j, wij, std::polar(1.0, 2 * phi)};
    }
  });
  std::vector<ConnectionTerm> terms;
  terms.reserve(slots.size());
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    for (int k = 0; k < 3; ++k) area[triangles[f][k]] += faceArea[f] / 3;
    for (std::size_t k = 3 * f; k < 3 * f + 3; ++k)
      if (slots[k].w != 0) terms.push_back(slots[k]);
  }
  const double lambda = 1.0 / (static_cast<double>(length) * length);
  std::vector<Complex> rhs(n);
  // The data term s |u_v - 1|^2, s the vertex's share of the anisotropy; a vanishing regulariser
  // keeps the system definite on a component with no data (umbilic everywhere): there the field
  // is the Laplacian's smoothest, fixed by the first vertex.
  auto dataWeight = [&](std::size_t v) { return lambda * aniso[v] / mean * area[v]; };
  auto regulariser = [&](std::size_t v) { return 1e-9 * lambda * area[v]; };
  for (std::size_t v = 0; v < n; ++v) rhs[v].re = static_cast<float>(dataWeight(v) + regulariser(v));
  const ConnectionMatrix A = connectionMatrix(
      n, terms, [&](std::size_t v, double weights) { return weights + dataWeight(v) + regulariser(v); });
  // Conjugate gradients from the estimate itself (u = 1 in every frame); a sparse Cholesky gives
  // the same field but its fill-in made it 0.43 s on the horse.
  std::vector<Complex> u(n, Complex{1.0F, 0.0F});
  conjugateGradients(A, rhs, u, 1e-4, 4000);
  for (std::size_t v = 0; v < n; ++v) {
    const std::complex<float> z(u[v].re, u[v].im);
    if (!(std::abs(z) > 1e-30F) || !std::isfinite(z.real()) || !std::isfinite(z.imag())) continue;
    const double theta = 0.5 * std::arg(z);
    const glm::dvec3 d = std::cos(theta) * e1[v] + std::sin(theta) * e2[v];
    c.t1[v] = glm::vec3(glm::normalize(d));
    c.t2[v] = glm::cross(c.normal[v], c.t1[v]);
  }
}

std::size_t singularFaces(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                          const std::vector<glm::vec3>& t1) {
  std::size_t count = 0;
  for (const Triangle& t : triangles) {
    const glm::dvec3 a(positions[t[0]]), b(positions[t[1]]), cc(positions[t[2]]);
    const glm::dvec3 nrm = glm::cross(b - a, cc - a);
    if (!(glm::dot(nrm, nrm) > 0)) continue;
    const glm::dvec3 f1 = glm::normalize(b - a), f2 = glm::normalize(glm::cross(nrm, b - a));
    double ang[3];
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 d(t1[t[k]]);
      ang[k] = 2 * std::atan2(glm::dot(d, f2), glm::dot(d, f1)); // doubled: a line's angle
    }
    double turn = 0;
    for (int k = 0; k < 3; ++k) {
      double d = ang[(k + 1) % 3] - ang[k];
      d -= 2 * M_PI * std::round(d / (2 * M_PI));
      turn += d;
    }
    count += std::abs(turn) > M_PI; // a multiple of 2 pi: 0 or not
  }
  return count;
}

} // namespace nprt::preprocess
