#include "nprt/core/parallel.hpp"
#include "nprt/preprocess/curvature.hpp"

#include "nprt/preprocess/symmetric2.hpp"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>

namespace nprt::preprocess {

Curvature taubin1995(MeshGeometry& g, NormalWeighting weighting) {
  const std::vector<glm::vec3>& positions = g.positions();
  const std::vector<Triangle>& triangles = g.triangles();
  const std::size_t nv = g.vertexCount();
  Curvature c = unestimated(g, weighting);
  const VertexTriangles& vt = g.vertexTriangles();
  const std::vector<double>& faceArea = g.faceAreas();

  parallel::forRange<std::size_t>(0, nv, 512, [&](const auto& range) {
    struct Neighbour {
      Index v;
      double w;
    };
    std::vector<Neighbour> ring;
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      const glm::dvec3 n(c.normal[i]);
      const glm::dvec3 vi(positions[i]);
      // Step 3: w_ij proportional to the summed area of the triangles on edge ij.
      ring.clear();
      for (Index k = vt.offsets[i]; k < vt.offsets[i + 1]; ++k) {
        const Triangle& t = triangles[vt.items[k]];
        const double area = faceArea[vt.items[k]];
        for (Index v : t) {
          if (v == i) continue;
          auto it = std::find_if(ring.begin(), ring.end(), [v](const Neighbour& nb) { return nb.v == v; });
          if (it == ring.end())
            ring.push_back({v, area});
          else
            it->w += area;
        }
      }
      double wsum = 0;
      for (const Neighbour& nb : ring) wsum += nb.w;
      if (ring.size() < 2 || !(wsum > 0)) continue;

      // Step 5 first: the Householder reflection Q mapping E1 to +-n; its columns 2, 3 span the
      // tangent plane, and only the minor of Q^T M Q on them is needed.
      const glm::dvec3 e1(1, 0, 0);
      const double lm = glm::length(e1 - n), lp = glm::length(e1 + n);
      const glm::dvec3 W = lm > lp ? (e1 - n) / lm : (e1 + n) / lp;
      const glm::dvec3 q2 = glm::dvec3(0, 1, 0) - 2.0 * W.y * W, q3 = glm::dvec3(0, 0, 1) - 2.0 * W.z * W;

      // Steps 2 and 4: M = sum w_ij kappa_ij T_ij T_ij^T, accumulated directly as its minor
      // m_ab = q_a^T M q_b = sum w_ij kappa_ij (T_ij . q_a)(T_ij . q_b) (M itself is never needed).
      double m11 = 0, m12 = 0, m22 = 0;
      for (const Neighbour& nb : ring) {
        const glm::dvec3 d = glm::dvec3(positions[nb.v]) - vi;
        const double len2 = glm::dot(d, d);
        const glm::dvec3 tp = d - glm::dot(d, n) * n;
        const double tl = glm::length(tp);
        if (!(len2 > 0) || !(tl > 0)) continue;
        const double kappa = 2.0 * glm::dot(n, -d) / len2; // 2 n.(v_i - v_j) / |v_j - v_i|^2: convex positive
        const double a = glm::dot(tp, q2) / tl, b = glm::dot(tp, q3) / tl; // T_ij in the tangent frame
        const double wk = (nb.w / wsum) * kappa;
        m11 += wk * a * a, m12 += wk * a * b, m22 += wk * b * b;
      }

      // Step 6: a Givens rotation diagonalising the minor, theta = atan2(2 m12, m11 - m22) / 2
      // (symmetric2.hpp); its diagonal as it falls, the order is step 7's.
      const Symmetric2Eigen eig = givensEigen2(m11, m12, m22);
      const double a11 = eig.l1, a22 = eig.l2;
      glm::dvec3 d1 = eig.e1.x * q2 + eig.e1.y * q3, d2 = eig.e2.x * q2 + eig.e2.y * q3;

      // Step 7: principal curvatures from the eigenvalues, ordered k1 >= k2.
      double k1 = 3 * a11 - a22, k2 = 3 * a22 - a11;
      if (k1 < k2) std::swap(k1, k2), std::swap(d1, d2);
      storeEstimate(c, i, k1, k2, d1);
    }
  });
  return c;
}

} // namespace nprt::preprocess
