#pragma once
// `nprt view`: the report's interactive viewer (REPORT.md, "Controls"), a GLFW window with an
// OpenGL 4.5 core context on X11, on either backend, switchable live. The CPU backend's frame is
// uploaded as a texture and drawn unscaled (texelFetch at gl_FragCoord: one texel per pixel, no
// filtering), the GL backend's FBO is blitted: what the window shows is exactly the backend's image.
// Keys (lowercase): W A S D Z space move, left drag looks, Q spins the model, E prints the frame
// rate once a second, R the next style; beyond the report: B backend, L lines, T estimator, right
// drag moves the light, O hides the light's sphere, P screenshot, C split view CPU | GL | their overlay
// (reference/compare.hpp), H help, Esc quits. controls.hpp has the motion model, replay.hpp the replay format.

#include "nprt/shading/scene.hpp"

#include <filesystem>
#include <string>

namespace nprt::viewer {

struct ViewerOptions {
  std::filesystem::path mesh;
  shading::SceneOptions scene; ///< the start: style, camera (as `nprt render` frames it), light, lines, estimator
  bool embreeLines = false;    ///< --line-visibility embree: ray-cast line visibility, per frame
  shading::Backend backend = shading::Backend::Cpu;
  std::string replay; ///< a timed script of input events, replayed on a fixed clock
  std::string record; ///< write the live run's events in the replay format
  int frames = 0;     ///< with --replay: render this many frames (writing each to outDir), then quit
  std::filesystem::path outDir;
  int threads = 0;
};

/// Runs the viewer until Esc, the window is closed, or a replay's frames are done. Throws
/// nprt::Error (no display, no OpenGL 4.5 context, a malformed replay file: the last before any
/// window opens).
int runViewer(const ViewerOptions& options);

} // namespace nprt::viewer
