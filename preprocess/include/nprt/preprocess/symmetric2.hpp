#pragma once
// The eigen-decomposition of a symmetric 2x2 matrix [[p, q], [q, r]]: the one routine every
// estimator and the test surfaces' shape operators use. One Givens (Jacobi) rotation by
// theta = atan2(2 q, p - r) / 2 (Golub & Van Loan, 8.5; Taubin 1995, step 6), its cosine and sine
// from those of 2 theta by the half-angle formulas: no trigonometric call, and the division is by
// whichever of cos, sin is >= 1/sqrt(2), never by q.

#include <glm/glm.hpp>

#include <cmath>
#include <utility>

namespace nprt::preprocess {

struct Symmetric2Eigen {
  double l1, l2;     ///< eigenvalues (ordered l1 >= l2 by symmetricEigen2 only)
  glm::dvec2 e1, e2; ///< their unit eigenvectors, e2 = e1 turned by +90 degrees (or -90 once sorted)
  double half() const { return std::abs(l1 - l2) / 2; }
};

/// The rotation's diagonal as it falls: l1 along e1 = (cos theta, sin theta). theta = 0 where the
/// matrix is a multiple of I (any direction is an eigenvector).
inline Symmetric2Eigen givensEigen2(double p, double q, double r) {
  const double cs2num = p - r, sn2num = 2.0 * q, rr = std::sqrt(cs2num * cs2num + sn2num * sn2num);
  double cs = 1.0, sn = 0.0;
  if (rr > 0) {
    const double c2 = cs2num / rr, s2 = sn2num / rr;
    if (c2 >= 0)
      cs = std::sqrt(0.5 * (1 + c2)), sn = s2 / (2 * cs);
    else
      sn = std::copysign(std::sqrt(0.5 * (1 - c2)), s2), cs = s2 / (2 * sn);
  }
  const double a11 = cs * cs * p + 2 * cs * sn * q + sn * sn * r;
  const double a22 = sn * sn * p - 2 * cs * sn * q + cs * cs * r;
  return {a11, a22, glm::dvec2(cs, sn), glm::dvec2(-sn, cs)};
}

/// The same, ordered: l1 >= l2.
inline Symmetric2Eigen symmetricEigen2(double p, double q, double r) {
  Symmetric2Eigen e = givensEigen2(p, q, r);
  if (e.l1 < e.l2) std::swap(e.l1, e.l2), std::swap(e.e1, e.e2);
  return e;
}

} // namespace nprt::preprocess
