#pragma once
// The orbit camera of `nprt render`: the model sits in the unit sphere at the origin (preprocess's
// unit-sphere normalisation); the eye circles it at `distance`, azimuth around the up axis and
// elevation above the equator, looking at the centre. Matrices are GL's (column-major,
// right-handed eye space looking down -z, clip depth -w..w).

#include "nprt/preprocess/feature_edges.hpp"

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <optional>
#include <string_view>

namespace nprt::shading {

/// The model's up axis, either way along it: a Y-down mesh stands with NegY.
enum class UpAxis { X, Y, Z, NegX, NegY, NegZ };

/// "x", "y", "z" (or "+x", ...) and "-x", "-y", "-z"; nullopt for anything else.
std::optional<UpAxis> parseUpAxis(std::string_view name);
/// The canonical spelling: "x", "y", "z", "-x", "-y", "-z".
std::string_view upAxisName(UpAxis up);

enum class Projection { Perspective, Orthographic };

struct CameraParams {
  float azimuthDeg = 0.0F;
  float elevationDeg = 0.0F;
  float distance = 0.0F; ///< 0: frame the unit sphere (distance = 1.1 / sin(fov / 2))
  float fovDeg = 35.0F;  ///< vertical field of view (perspective)
  UpAxis up = UpAxis::Y;
  Projection projection = Projection::Perspective;
  /// The orthographic view's height in model units (the model fills the unit sphere); 0: frame
  /// the unit sphere as the perspective camera does, 2.2 across the smaller side.
  float orthoHeight = 0.0F;
  /// `--view auto`: azimuth and elevation are chosen for the mesh when its scene is made
  /// (scene.hpp's chooseView), and these two are then the ones chosen.
  bool autoView = false;
};

struct Camera {
  glm::mat4 view{1.0F};
  glm::mat4 projection{1.0F};
  glm::vec3 eye{0.0F};
  float near = 0.1F, far = 10.0F;
  bool orthographic = false;
  glm::vec3 toViewer{0.0F, 0.0F, 1.0F}; ///< model frame: the unit vector from the scene to the eye
  /// What view-dependent lines and silhouettes are found for: the eye point, or the direction.
  preprocess::Viewpoint viewpoint() const {
    return orthographic ? preprocess::Viewpoint::towards(toViewer) : preprocess::Viewpoint(eye);
  }
};

/// The camera for a viewport of aspect width / height.
Camera orbitCamera(const CameraParams& p, float aspect);

/// A free camera, the viewer's (and `nprt render --pose`): the eye's position in the model's
/// frame, where it looks (yaw about the up axis from the front direction towards the right one,
/// pitch above the equator, degrees, as the orbit camera's azimuth and elevation), and the model's
/// spin about its up axis (degrees), its model matrix. The light is fixed to the eye (eye space),
/// so the spin goes into the view (model-view) matrix, and Camera::eye is the
/// eye in the model's own frame (what silhouettes are found for).
struct Pose {
  glm::vec3 eye{0.0F};
  float yawDeg = 0.0F, pitchDeg = 0.0F, spinDeg = 0.0F;
};

/// The up, front and right directions of an up axis (front: azimuth 0; right: azimuth 90). A
/// negative axis is its positive one's frame turned half a turn about front (up and right
/// negated), so that the view from the front of a mesh with --up -y is the view with --up y
/// turned upside down.
struct Frame {
  glm::vec3 up, front, right;
};
Frame frameOf(UpAxis up);

/// The unit direction of yaw / pitch (the orbit camera's formula for azimuth / elevation).
glm::vec3 directionOf(UpAxis up, float yawDeg, float pitchDeg);

/// The camera of a pose. Near and far hug the unit sphere as the orbit camera's do; near never
/// below 1% of the eye's distance, nor below 0.005 when the eye is inside the model's sphere.
/// The lens (field of view or orthographic height) and up axis are `p`'s.
Camera poseCamera(const Pose& pose, const CameraParams& p, float aspect);

/// The pose that looks as orbitCamera(p, aspect) does: the start of the viewer.
Pose orbitPose(const CameraParams& p, float aspect);

/// GL's normal matrix, transpose(inverse(mat3(modelView))).
glm::mat3 normalMatrix(const glm::mat4& modelView);

} // namespace nprt::shading
