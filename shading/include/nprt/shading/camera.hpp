#pragma once
// The orbit camera of `nprt render`: the model sits in the unit sphere at the origin (preprocess's
// unit-sphere normalisation); the eye circles it at `distance`, azimuth around the up axis and
// elevation above the equator, looking at the centre. Matrices are GL's (column-major,
// right-handed eye space looking down -z, clip depth -w..w).

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace nprt::shading {

enum class UpAxis { X, Y, Z };

struct CameraParams {
  float azimuthDeg = 0.0F;
  float elevationDeg = 0.0F;
  float distance = 0.0F; ///< 0: frame the unit sphere (distance = 1.1 / sin(fov / 2))
  float fovDeg = 35.0F;  ///< vertical field of view
  UpAxis up = UpAxis::Y;
};

struct Camera {
  glm::mat4 view{1.0F};
  glm::mat4 projection{1.0F};
  glm::vec3 eye{0.0F};
  float near = 0.1F, far = 10.0F;
};

/// The camera for a viewport of aspect width / height.
Camera orbitCamera(const CameraParams& p, float aspect);

/// GL's normal matrix, transpose(inverse(mat3(modelView))).
glm::mat3 normalMatrix(const glm::mat4& modelView);

} // namespace nprt::shading
