// Meyer, Desbrun, Schroeder, Barr 2003, "Discrete Differential-Geometry Operators for
// Triangulated 2-Manifolds": the mean curvature normal from the cotangent formula,
//   K(x_i) = 1 / (2 A_mixed) sum_j (cot a_ij + cot b_ij) (x_i - x_j),  H = K . n / 2,
// the Gaussian curvature from the angle deficit, K_G = (2 pi - sum theta_j) / A_mixed (pi instead
// of 2 pi on the boundary), k1,2 = H +- sqrt(max(0, H^2 - K_G)). The directions: a least-squares
// fit of the normal curvatures of the edges, 2 n . (x_i - x_j) / |x_j - x_i|^2, by a tangent
// tensor of trace 2H (CURVATURE.md); its eigenvectors give T1 and T2.

#include "nprt/core/parallel.hpp"
#include "nprt/preprocess/curvature.hpp"

#include "nprt/preprocess/symmetric2.hpp"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace nprt::preprocess {

Curvature meyer2003(MeshGeometry& g, NormalWeighting weighting) {
  const std::vector<glm::vec3>& positions = g.positions();
  const std::vector<Triangle>& triangles = g.triangles();
  const std::size_t nv = g.vertexCount();
  Curvature c = unestimated(g, weighting);
  const VertexTriangles& vt = g.vertexTriangles();
  const Connectivity& conn = g.connectivity();

  parallel::forRange<std::size_t>(0, nv, 512, [&](const auto& range) {
    struct Neighbour {
      Index v;
      double cotSum, area;
    };
    std::vector<Neighbour> ring;
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      const glm::vec3 ta = c.t1[i], tb = c.t2[i]; // the default frame, the fit's axes
      const glm::dvec3 xi(positions[i]), n(c.normal[i]);
      double area = 0, angleSum = 0;
      glm::dvec3 K(0.0);
      ring.clear();
      for (Index k = vt.offsets[i]; k < vt.offsets[i + 1]; ++k) {
        const Index f = vt.items[k];
        const Triangle& t = triangles[f];
        const int ci = t[0] == i ? 0 : (t[1] == i ? 1 : 2);
        const Index j = t[(ci + 1) % 3], l = t[(ci + 2) % 3];
        const glm::dvec3 xj(positions[j]), xl(positions[l]);
        // The corner's angle, cotangents and mixed area (geometry.hpp's routine, computed here in
        // the loop: storing them for every corner costs more than they do).
        const Corner corner = preprocess::corner(xi, xj, xl);
        if (!(corner.twiceArea > 0)) continue;
        const double cotJ = corner.cotJ, cotL = corner.cotL;
        angleSum += corner.angle;
        area += corner.mixedArea;
        const double triArea = 0.5 * corner.twiceArea;
        // The cotangent weights: edge ij is opposite corner l, edge il opposite corner j.
        K += cotL * (xi - xj) + cotJ * (xi - xl);
        for (auto [v, cot] : {std::pair{j, cotL}, std::pair{l, cotJ}}) {
          auto it = std::find_if(ring.begin(), ring.end(), [w = v](const Neighbour& nb) { return nb.v == w; });
          if (it == ring.end())
            ring.push_back({v, cot, triArea});
          else
            it->cotSum += cot, it->area += triArea;
        }
      }
      if (ring.size() < 3 || !(area > 0)) continue;
      K /= 2 * area;
      const double H = glm::dot(K, n) / 2;
      const double deficit =
          (conn.isBoundaryVertex(static_cast<Index>(i)) ? std::numbers::pi : 2 * std::numbers::pi) - angleSum;
      const double KG = deficit / area;
      const double root = std::sqrt(std::max(0.0, H * H - KG));
      const double k1 = H + root, k2 = H - root;
      // Directions: fit B = [[p, q], [q, 2H - p]] to the edges' normal curvatures.
      const glm::dvec3 u(ta), v(tb);
      double A00 = 0, A01 = 0, A11 = 0, r0 = 0, r1 = 0;
      for (const Neighbour& nb : ring) {
        const glm::dvec3 d = glm::dvec3(positions[nb.v]) - xi;
        const glm::dvec3 tp = d - glm::dot(d, n) * n;
        const double tl = glm::length(tp), len2 = glm::dot(d, d);
        if (!(tl > 0) || !(len2 > 0)) continue;
        const double cs = glm::dot(tp, u) / tl, sn = glm::dot(tp, v) / tl;
        const double kappa = 2 * glm::dot(n, -d) / len2;
        // kappa ~ p cs^2 + 2 q cs sn + (2H - p) sn^2 = p (cs^2 - sn^2) + q (2 cs sn) + 2H sn^2.
        const double f0 = cs * cs - sn * sn, f1 = 2 * cs * sn, y = kappa - 2 * H * sn * sn, w = nb.area;
        A00 += w * f0 * f0, A01 += w * f0 * f1, A11 += w * f1 * f1, r0 += w * f0 * y, r1 += w * f1 * y;
      }
      const double det = A00 * A11 - A01 * A01;
      double p = H, q = 0;
      if (std::abs(det) > 1e-300) p = (r0 * A11 - r1 * A01) / det, q = (A00 * r1 - A01 * r0) / det;
      const glm::dvec2 e = symmetricEigen2(p, q, 2 * H - p).e1; // the eigenvector of the larger eigenvalue
      const glm::dvec3 d1 = e.x * u + e.y * v;
      storeEstimate(c, i, k1, k2, d1);
    }
  });
  return c;
}

} // namespace nprt::preprocess
