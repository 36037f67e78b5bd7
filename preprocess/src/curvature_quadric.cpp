// Osculating quadric (Goldfeather & Interrante 2004; libigl's principal_curvature): in the frame
// (u, v, n) of each vertex, a least-squares fit of z = a x^2 + b x y + c y^2 + d x + e y to the
// vertices of its k-ring (the linear terms absorb the error of the vertex normal); the shape
// operator of the fitted height field at the vertex, S = I^-1 II, gives the principal
// curvatures and directions. z runs along the outward normal, so a convex surface bends to
// negative z: the curvatures are the negated eigenvalues, making convex positive.

#include "nprt/core/parallel.hpp"
#include "nprt/preprocess/curvature.hpp"

#include "k_ring.hpp"

#include <glm/glm.hpp>

#include <cmath>

namespace nprt::preprocess {

namespace {
// Solves the 5x5 symmetric system A x = b by Gaussian elimination with partial pivoting;
// false when singular.
bool solve5(double A[5][5], double b[5], double x[5]) {
  int p[5] = {0, 1, 2, 3, 4};
  for (int col = 0; col < 5; ++col) {
    int best = col;
    for (int r = col + 1; r < 5; ++r)
      if (std::abs(A[p[r]][col]) > std::abs(A[p[best]][col])) best = r;
    std::swap(p[col], p[best]);
    const double piv = A[p[col]][col];
    if (!(std::abs(piv) > 1e-30)) return false;
    for (int r = col + 1; r < 5; ++r) {
      const double f = A[p[r]][col] / piv;
      for (int c = col; c < 5; ++c) A[p[r]][c] -= f * A[p[col]][c];
      b[p[r]] -= f * b[p[col]];
    }
  }
  for (int r = 4; r >= 0; --r) {
    double s = b[p[r]];
    for (int c = r + 1; c < 5; ++c) s -= A[p[r]][c] * x[c];
    x[r] = s / A[p[r]][r];
  }
  for (int i = 0; i < 5; ++i)
    if (!std::isfinite(x[i])) return false;
  return true;
}
} // namespace

Curvature quadricFit(MeshGeometry& g, int rings, NormalWeighting weighting) {
  const std::vector<glm::vec3>& positions = g.positions();
  const std::vector<Triangle>& triangles = g.triangles();
  const std::size_t nv = g.vertexCount();
  Curvature c = unestimated(g, weighting);
  const VertexTriangles& vt = g.vertexTriangles();

  parallel::PerThread<KRing> perThread;
  parallel::forRange<std::size_t>(0, nv, 256, [&](const auto& range) {
    KRing& kring = perThread.local();
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      const glm::vec3 a = c.t1[i], b = c.t2[i]; // the default frame, the fit's axes
      const std::vector<Index>& ring = kring.find(vt, triangles, static_cast<Index>(i), rings);
      if (ring.size() < 5) continue;
      const glm::dvec3 n(c.normal[i]), u(a), v(b), o(positions[i]);
      double A[5][5] = {}, rhs[5] = {};
      for (Index w : ring) {
        const glm::dvec3 d = glm::dvec3(positions[w]) - o;
        const double x = glm::dot(d, u), y = glm::dot(d, v), z = glm::dot(d, n);
        const double row[5] = {x * x, x * y, y * y, x, y};
        for (int r = 0; r < 5; ++r) {
          for (int s = 0; s < 5; ++s) A[r][s] += row[r] * row[s];
          rhs[r] += row[r] * z;
        }
      }
      double q[5];
      if (!solve5(A, rhs, q)) continue;
      // Shape operator of z = f(x, y) at the origin: I = [[1 + fx^2, fx fy], [fx fy, 1 + fy^2]],
      // II = [[fxx, fxy], [fxy, fyy]] / sqrt(1 + fx^2 + fy^2).
      const double fx = q[3], fy = q[4], fxx = 2 * q[0], fxy = q[1], fyy = 2 * q[2];
      const double W = std::sqrt(1 + fx * fx + fy * fy);
      const double E = 1 + fx * fx, F = fx * fy, G = 1 + fy * fy, det = E * G - F * F;
      const double L = fxx / W, M = fxy / W, N = fyy / W;
      // S = I^-1 II (not symmetric): [[s11, s12], [s21, s22]].
      const double s11 = (G * L - F * M) / det, s12 = (G * M - F * N) / det;
      const double s21 = (E * M - F * L) / det, s22 = (E * N - F * M) / det;
      const double tr = s11 + s22, dt = s11 * s22 - s12 * s21;
      const double disc = std::sqrt(std::max(0.0, tr * tr / 4 - dt));
      const double l1 = tr / 2 + disc, l2 = tr / 2 - disc; // eigenvalues, l1 >= l2
      // Convex positive: k = -lambda, so k1 = -l2 (its direction the eigenvector of l2).
      const double k1 = -l2, k2 = -l1;
      // Eigenvector of l2 in parameter space, as a 3D direction a (1, 0, fx) + b (0, 1, fy).
      glm::dvec2 e = std::abs(s12) > std::abs(s21) ? glm::dvec2(s12, l2 - s11) : glm::dvec2(l2 - s22, s21);
      if (!(glm::length(e) > 1e-12)) e = std::abs(s11 - l2) < std::abs(s22 - l2) ? glm::dvec2(1, 0) : glm::dvec2(0, 1);
      glm::dvec3 d1 = e.x * (u + fx * n) + e.y * (v + fy * n);
      // The fitted surface's normal (-fx, -fy, 1) in the frame is the estimate's normal, and d1 is
      // tangent to it: projecting d1 into the vertex normal's plane instead would add that normal's
      // error to T1.
      storeEstimate(c, i, k1, k2, d1, glm::vec3(glm::normalize(n - fx * u - fy * v)));
    }
  });
  return c;
}

} // namespace nprt::preprocess
