#include "nprt/shading/camera.hpp"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>

namespace nprt::shading {

std::optional<UpAxis> parseUpAxis(std::string_view name) {
  const bool negative = !name.empty() && name.front() == '-';
  if (!name.empty() && (name.front() == '-' || name.front() == '+')) name.remove_prefix(1);
  if (name == "x") return negative ? UpAxis::NegX : UpAxis::X;
  if (name == "y") return negative ? UpAxis::NegY : UpAxis::Y;
  if (name == "z") return negative ? UpAxis::NegZ : UpAxis::Z;
  return std::nullopt;
}

std::string_view upAxisName(UpAxis up) {
  switch (up) {
  case UpAxis::X: return "x";
  case UpAxis::Z: return "z";
  case UpAxis::NegX: return "-x";
  case UpAxis::NegY: return "-y";
  case UpAxis::NegZ: return "-z";
  case UpAxis::Y: break;
  }
  return "y";
}

Frame frameOf(UpAxis up) {
  // Front (azimuth 0) and right (azimuth 90) directions in the plane orthogonal to up.
  switch (up) {
  case UpAxis::X: return {{1, 0, 0}, {0, 0, 1}, {0, 1, 0}};
  case UpAxis::Z: return {{0, 0, 1}, {0, -1, 0}, {1, 0, 0}};
  case UpAxis::NegX: return {{-1, 0, 0}, {0, 0, 1}, {0, -1, 0}};
  case UpAxis::NegY: return {{0, -1, 0}, {0, 0, 1}, {-1, 0, 0}};
  case UpAxis::NegZ: return {{0, 0, -1}, {0, -1, 0}, {-1, 0, 0}};
  case UpAxis::Y: break;
  }
  return {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}};
}

glm::vec3 directionOf(UpAxis upAxis, float yawDeg, float pitchDeg) {
  const auto [up, front, right] = frameOf(upAxis);
  const float az = glm::radians(yawDeg), el = glm::radians(pitchDeg);
  return std::cos(el) * (std::cos(az) * front + std::sin(az) * right) + std::sin(el) * up;
}

namespace {
float framingDistance(const CameraParams& p, float aspect) {
  const float fov = glm::radians(p.fovDeg);
  // The unit sphere fits the smaller of the two fields of view with a 10% margin.
  const float halfMin = std::min(fov / 2, std::atan(std::tan(fov / 2) * aspect));
  return p.distance > 0 ? p.distance : 1.1F / std::sin(halfMin);
}
/// The projection of `p`'s lens: perspective by its field of view, or orthographic with its
/// height (the unit sphere's 2.2 across the smaller side when 0).
glm::mat4 projectionOf(const CameraParams& p, float aspect, float near, float far) {
  if (p.projection == Projection::Perspective) return glm::perspective(glm::radians(p.fovDeg), aspect, near, far);
  const float h = 0.5F * (p.orthoHeight > 0 ? p.orthoHeight : 2.2F / std::min(1.0F, aspect));
  return glm::ortho(-h * aspect, h * aspect, -h, h, near, far);
}
} // namespace

Camera poseCamera(const Pose& pose, const CameraParams& p, float aspect) {
  const UpAxis upAxis = p.up;
  const Frame f = frameOf(upAxis);
  const glm::mat4 spin = glm::rotate(glm::mat4(1.0F), glm::radians(pose.spinDeg), f.up);
  const glm::vec3 forward = directionOf(upAxis, pose.yawDeg, pose.pitchDeg);
  const float distance = glm::length(pose.eye);
  Camera c;
  c.near = std::max({distance - 1.05F, 0.01F * distance, 0.005F});
  c.far = distance + 1.05F;
  // Looking straight up or down: the front direction is the up vector there (as orbitCamera).
  const float el = glm::radians(pose.pitchDeg);
  const glm::vec3 camUp = std::abs(std::cos(el)) < 1e-4F ? std::copysign(1.0F, std::sin(el)) * f.front : f.up;
  // The model matrix is the spin: modelView = lookAt * spin, and the eye in the model's own frame
  // (for silhouettes) is inverse(spin) * eye.
  c.view = glm::lookAt(pose.eye, pose.eye + forward, camUp) * spin;
  c.eye = glm::vec3(glm::inverse(spin) * glm::vec4(pose.eye, 1.0F));
  c.orthographic = p.projection == Projection::Orthographic;
  c.toViewer = -glm::normalize(glm::vec3(glm::inverse(spin) * glm::vec4(forward, 0.0F)));
  c.projection = projectionOf(p, aspect, c.near, c.far);
  return c;
}

Pose orbitPose(const CameraParams& p, float aspect) {
  // The orbit eye looks at the centre: yaw and pitch are the opposite direction's.
  Pose pose;
  pose.eye = framingDistance(p, aspect) * directionOf(p.up, p.azimuthDeg, p.elevationDeg);
  pose.yawDeg = p.azimuthDeg + 180.0F;
  pose.pitchDeg = -p.elevationDeg;
  return pose;
}

Camera orbitCamera(const CameraParams& p, float aspect) {
  const Frame f = frameOf(p.up);
  const float distance = framingDistance(p, aspect);
  const float el = glm::radians(p.elevationDeg);
  Camera c;
  c.eye = distance * directionOf(p.up, p.azimuthDeg, p.elevationDeg);
  // Near and far hug the unit sphere; near never below 1% of the distance (depth precision).
  c.near = std::max(distance - 1.05F, 0.01F * distance);
  c.far = distance + 1.05F;
  // Elevation of +-90 degrees looks along up: use front as the up vector there.
  const glm::vec3 camUp = std::abs(std::cos(el)) < 1e-4F ? -std::copysign(1.0F, std::sin(el)) * f.front : f.up;
  c.view = glm::lookAt(c.eye, glm::vec3(0.0F), camUp);
  c.orthographic = p.projection == Projection::Orthographic;
  c.toViewer = glm::normalize(c.eye);
  c.projection = projectionOf(p, aspect, c.near, c.far);
  return c;
}

glm::mat3 normalMatrix(const glm::mat4& modelView) { return glm::transpose(glm::inverse(glm::mat3(modelView))); }

} // namespace nprt::shading
