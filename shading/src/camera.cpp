#include "nprt/shading/camera.hpp"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>

namespace nprt::shading {

Camera orbitCamera(const CameraParams& p, float aspect) {
  // Front (azimuth 0) and right (azimuth 90) directions in the plane orthogonal to up.
  glm::vec3 up{0, 1, 0}, front{0, 0, 1}, right{1, 0, 0};
  switch (p.up) {
  case UpAxis::X: up = {1, 0, 0}, front = {0, 0, 1}, right = {0, 1, 0}; break;
  case UpAxis::Y: up = {0, 1, 0}, front = {0, 0, 1}, right = {1, 0, 0}; break;
  case UpAxis::Z: up = {0, 0, 1}, front = {0, -1, 0}, right = {1, 0, 0}; break;
  }
  const float fov = glm::radians(p.fovDeg);
  // The unit sphere fits the smaller of the two fields of view with a 10% margin.
  const float halfMin = std::min(fov / 2, std::atan(std::tan(fov / 2) * aspect));
  const float distance = p.distance > 0 ? p.distance : 1.1F / std::sin(halfMin);
  const float az = glm::radians(p.azimuthDeg), el = glm::radians(p.elevationDeg);
  const glm::vec3 dir = std::cos(el) * (std::cos(az) * front + std::sin(az) * right) + std::sin(el) * up;
  Camera c;
  c.eye = distance * dir;
  // Near and far hug the unit sphere; near never below 1% of the distance (depth precision).
  c.near = std::max(distance - 1.05F, 0.01F * distance);
  c.far = distance + 1.05F;
  // Elevation of +-90 degrees looks along up: use front as the up vector there.
  const glm::vec3 camUp = std::abs(std::cos(el)) < 1e-4F ? -std::copysign(1.0F, std::sin(el)) * front : up;
  c.view = glm::lookAt(c.eye, glm::vec3(0.0F), camUp);
  c.projection = glm::perspective(fov, aspect, c.near, c.far);
  return c;
}

glm::mat3 normalMatrix(const glm::mat4& modelView) { return glm::transpose(glm::inverse(glm::mat3(modelView))); }

} // namespace nprt::shading
