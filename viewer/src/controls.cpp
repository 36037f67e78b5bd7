#include "nprt/viewer/controls.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace nprt::viewer {

Controls::Controls(const shading::Pose& start, shading::UpAxis up, float lightAz, float lightEl)
    : pose_(start), up_(up), lightAz_(lightAz), lightEl_(lightEl) {}

void Controls::apply(const InputEvent& e) {
  using T = InputEvent::Type;
  switch (e.type) {
  case T::KeyDown:
    if (e.key == 'q')
      spinning_ = !spinning_;
    else if (!std::strchr("wasdz ", e.key))
      pressed_.push_back(e.key);
    held_[static_cast<unsigned char>(e.key) & 127] = true;
    break;
  case T::KeyUp: held_[static_cast<unsigned char>(e.key) & 127] = false; break;
  case T::MouseDown: (e.button == 0 ? look_ : light_) = true; break;
  case T::MouseUp: (e.button == 0 ? look_ : light_) = false; break;
  case T::MouseMove: {
    double dx = mouseKnown_ ? e.x - mx_ : 0, dy = mouseKnown_ ? e.y - my_ : 0;
    if (!std::isfinite(dx) || !std::isfinite(dy)) dx = dy = 0; // a jump from -1e308 to 1e308: no turn

    mx_ = e.x, my_ = e.y, mouseKnown_ = true;
    if (look_) {
      // Dragging right turns the view right; dragging up looks up (window y grows downwards).
      // In double, wrapped before the cast: a drag of 1e308 pixels made the float infinite and
      // its fmod NaN (black frames).
      pose_.yawDeg = static_cast<float>(std::fmod(pose_.yawDeg + dx * kLookDegPerPixel, 360.0));
      pose_.pitchDeg = static_cast<float>(std::clamp(pose_.pitchDeg - dy * kLookDegPerPixel, -89.0, 89.0));
    }
    if (light_) {
      lightAz_ = static_cast<float>(std::fmod(lightAz_ + dx * kLightDegPerPixel, 360.0));
      lightEl_ = static_cast<float>(std::clamp(lightEl_ - dy * kLightDegPerPixel, -89.0, 89.0));
    }
    break;
  }
  case T::Resize:
  case T::Quit: break;
  }
}

void Controls::advance(double dt) {
  const shading::Frame f = shading::frameOf(up_);
  const glm::vec3 forward = shading::directionOf(up_, pose_.yawDeg, pose_.pitchDeg);
  const glm::vec3 right = glm::normalize(glm::cross(forward, f.up));
  glm::vec3 move(0.0F);
  if (held_['w']) move += forward;
  if (held_['s']) move -= forward;
  if (held_['d']) move += right;
  if (held_['a']) move -= right;
  if (held_['z']) move += f.up;
  if (held_[' ']) move -= f.up;
  pose_.eye += static_cast<float>(dt) * kSpeed * move;
  if (spinning_) pose_.spinDeg = std::fmod(pose_.spinDeg + static_cast<float>(dt) * kSpinDegPerSecond, 360.0F);
}

std::vector<char> Controls::pressed() {
  std::vector<char> p;
  p.swap(pressed_);
  return p;
}

bool Controls::moving() const {
  return look_ || light_ || held_['w'] || held_['a'] || held_['s'] || held_['d'] || held_['z'] || held_[' '];
}

} // namespace nprt::viewer
