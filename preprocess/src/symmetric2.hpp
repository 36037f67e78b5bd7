#pragma once
// The eigen-decomposition of a symmetric 2x2 matrix [[p, q], [q, r]], in closed form: what the
// normal cycle's tensor and the test surfaces' shape operators need.

#include <glm/glm.hpp>

#include <cmath>

namespace nprt::preprocess {

struct Symmetric2Eigen {
  double l1, l2; ///< eigenvalues, l1 >= l2
  glm::dvec2 e1; ///< an eigenvector of l1, not normalised; (1, 0) where l1 = l2 (any direction)
  double half;   ///< (l1 - l2) / 2
};

inline Symmetric2Eigen symmetricEigen2(double p, double q, double r) {
  const double mid = (p + r) / 2, half = std::sqrt((p - r) * (p - r) / 4 + q * q);
  const double l1 = mid + half;
  // (q, l1 - p) and (l1 - r, q) are both eigenvectors of l1; the longer is the better conditioned.
  const glm::dvec2 u(q, l1 - p), w(l1 - r, q);
  glm::dvec2 e = glm::dot(u, u) > glm::dot(w, w) ? u : w;
  if (!(glm::dot(e, e) > 0)) e = glm::dvec2(1, 0);
  return {l1, mid - half, e, half};
}

} // namespace nprt::preprocess
