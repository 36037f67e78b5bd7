#pragma once
// The viewer's controls (the report's, "Controls", and beyond), apart from any window: input
// events in, the pose and toggles out, so that a test can drive them without a display.
//   left drag: look (yaw and pitch)      W A S D: forward, left, back, right      Z / space: up / down
//   right drag: move the light           Q: spin the model about its up axis
// Movement runs at `speed` model units per second (the model fills the unit sphere), scaled by the
// time step, so it does not depend on the frame rate. Keys that act once (E, R, B, L, T, P, C, H,
// O, Esc) are handed to the viewer through pressed().

#include "nprt/shading/camera.hpp"
#include "nprt/viewer/replay.hpp"

#include <array>
#include <vector>

namespace nprt::viewer {

class Controls {
public:
  static constexpr float kSpeed = 1.0F; ///< model units per second: the unit sphere's radius
  static constexpr float kLookDegPerPixel = 0.2F;
  static constexpr float kLightDegPerPixel = 0.3F;
  static constexpr float kSpinDegPerSecond = 45.0F;

  Controls(const shading::Pose& start, shading::UpAxis up, float lightAzimuthDeg, float lightElevationDeg);

  /// One input event: keys held, mouse look and light drags, presses of the one-shot keys.
  void apply(const InputEvent& e);
  /// Moves the eye by the keys held and spins the model (if on), over dt seconds.
  void advance(double dt);
  /// The one-shot keys pressed since the last call (in order).
  std::vector<char> pressed();

  const shading::Pose& pose() const { return pose_; }
  float lightAzimuthDeg() const { return lightAz_; }
  float lightElevationDeg() const { return lightEl_; }
  bool spinning() const { return spinning_; }
  /// True while a movement key or a mouse button is held: the pose is still changing.
  bool moving() const;

private:
  shading::Pose pose_;
  shading::UpAxis up_;
  float lightAz_, lightEl_;
  std::array<bool, 128> held_{};
  bool look_ = false, light_ = false, spinning_ = false;
  double mx_ = 0, my_ = 0;
  bool mouseKnown_ = false;
  std::vector<char> pressed_;
};

} // namespace nprt::viewer
