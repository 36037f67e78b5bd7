#pragma once
// OpenGL, as a plugin opened on demand (as OpenImageIO and cairo are: oiio_plugin.hpp). The GL
// backend (reference/gl_*: EGL through libepoxy) and the viewer (GLFW over X11) bring libepoxy,
// libglfw, libX11, libxcb and five more into every process that links them: 2 ms of every start on
// this machine (a C program linked to glfw and epoxy against one that is not). libnprt_gl.so
// (gl_plugin.cpp) links them with the viewer, and nprt opens it the first time a command asks for
// `--backend gl`, `compare --backends cpu,gl` or `view`. The plugin is this build's own code (same
// compiler, same headers, its own copy of the static libraries), so C++ types cross the boundary;
// exceptions do not.

#include "nprt/raster/framebuffer.hpp"
#include "nprt/shading/scene.hpp"
#include <string>
#include <vector>

namespace nprt::viewer {
struct ViewerOptions;
}

namespace nprt::app {

struct GlPlugin {
  int abi; // kGlPluginAbi
  /// An OpenGL context made current on this thread (reference::GlContext); null with `error` set.
  void* (*openContext)(std::string& error);
  void (*closeContext)(void* context);
  /// GL_RENDERER, GL_VERSION and the EGL platform of a context.
  void (*describe)(const void* context, std::string& renderer, std::string& version, std::string& platform);
  /// reference::renderGl into `out`; false with `error` set on a GL failure.
  bool (*render)(void* context, const shading::Scene& scene, raster::Framebuffer& out, std::string& error);
  /// reference::renderGlSamples into `out` (a multisampled scene); false with `error` set.
  bool (*renderSamples)(void* context, const shading::Scene& scene, std::vector<raster::Framebuffer>& out,
                        std::string& error);
  /// viewer::runViewer's exit status, or -1 with `error` set (`usage`: a usage error).
  int (*view)(const viewer::ViewerOptions& options, std::string& error, bool& usage);
};

inline constexpr int kGlPluginAbi = 2;

/// The plugin, opened once per process; throws nprt::Error naming it and the reason when it
/// cannot be opened (`what` says what needed it).
const GlPlugin& glPlugin(const char* what);

/// An OpenGL context through the plugin, current on the thread that made it; throws nprt::Error
/// with a one-line reason when none can be made.
class GlBackend {
public:
  GlBackend();
  ~GlBackend();
  GlBackend(const GlBackend&) = delete;
  GlBackend& operator=(const GlBackend&) = delete;

  /// The scene rendered by OpenGL: colour, D24 depth and primitive ids, bottom row first.
  raster::Framebuffer render(const shading::Scene& scene);
  /// A multisampled scene's samples, one framebuffer each.
  std::vector<raster::Framebuffer> renderSamples(const shading::Scene& scene);
  std::string renderer() const; ///< GL_RENDERER
  std::string version() const;  ///< GL_VERSION
  std::string platform() const; ///< the EGL platform

private:
  const GlPlugin& plugin_;
  void* context_;
};

/// The viewer through the plugin (viewer::runViewer).
int runViewerPlugin(const viewer::ViewerOptions& options);

} // namespace nprt::app
