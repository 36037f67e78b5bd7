#pragma once
// Rusinkiewicz 2004, section 3: a tangent frame carried into another plane by the rotation about
// the axis orthogonal to both normals (the rotation that moves it least). The per-face curvature
// and derivative tensors are moved between face and vertex frames this way.

#include <glm/glm.hpp>

namespace nprt::preprocess::detail {

/// Rotates the frame (u, v) so that its normal u x v becomes the unit vector n.
inline void rotateFrame(glm::dvec3& u, glm::dvec3& v, const glm::dvec3& n) {
  const glm::dvec3 oldN = glm::cross(u, v);
  const double d = glm::dot(oldN, n);
  if (d <= -1.0) {
    u = -u, v = -v;
    return;
  }
  const glm::dvec3 perp = n - d * oldN;
  const glm::dvec3 dperp = (oldN + n) / (1.0 + d);
  u -= dperp * glm::dot(u, perp);
  v -= dperp * glm::dot(v, perp);
}

/// A vertex's frame (a, b) rotated into the plane of normal n, in the coordinates of that plane's
/// frame (u, v): (a.u, a.v, b.u, b.v), what a per-face tensor is carried between frames with.
struct FrameInFace {
  double u1, v1, u2, v2;
};
inline FrameInFace frameInFace(glm::dvec3 a, glm::dvec3 b, const glm::dvec3& n, const glm::dvec3& u,
                               const glm::dvec3& v) {
  rotateFrame(a, b, n);
  return {glm::dot(a, u), glm::dot(a, v), glm::dot(b, u), glm::dot(b, v)};
}

} // namespace nprt::preprocess::detail
