// The OpenGL plugin's side in nprt (gl_plugin.hpp): opening it, and its functions as C++ calls.

#include "gl_plugin.hpp"
#include "nprt/imageio/plugins.hpp"

#include "nprt/core/error.hpp"
#include "nprt/viewer/viewer.hpp"

namespace nprt::app {

const GlPlugin& glPlugin(const char* what) {
  static std::string error;
  static const auto* plugin =
      static_cast<const GlPlugin*>(imageio::openPlugin("libnprt_gl.so", "nprt_gl_plugin", kGlPluginAbi, error));
  if (!plugin) throw Error(std::string(what).append(" needs the OpenGL plugin: ").append(error));
  return *plugin;
}

GlBackend::GlBackend() : plugin_(glPlugin("the OpenGL backend")), context_(nullptr) {
  std::string error;
  context_ = plugin_.openContext(error);
  if (!context_) throw Error(error);
}
GlBackend::~GlBackend() { plugin_.closeContext(context_); }

raster::Framebuffer GlBackend::render(const shading::Scene& scene) {
  raster::Framebuffer out(1, 1);
  if (std::string error; !plugin_.render(context_, scene, out, error)) throw Error(error);
  return out;
}
std::vector<raster::Framebuffer> GlBackend::renderSamples(const shading::Scene& scene) {
  std::vector<raster::Framebuffer> out;
  if (std::string error; !plugin_.renderSamples(context_, scene, out, error)) throw Error(error);
  return out;
}

std::string GlBackend::renderer() const {
  std::string r, v, p;
  plugin_.describe(context_, r, v, p);
  return r;
}
std::string GlBackend::version() const {
  std::string r, v, p;
  plugin_.describe(context_, r, v, p);
  return v;
}
std::string GlBackend::platform() const {
  std::string r, v, p;
  plugin_.describe(context_, r, v, p);
  return p;
}

int runViewerPlugin(const viewer::ViewerOptions& options) {
  const GlPlugin& plugin = glPlugin("nprt view");
  std::string error;
  bool usage = false;
  const int status = plugin.view(options, error, usage);
  if (status >= 0) return status;
  if (usage) throw UsageError(error);
  throw Error(error);
}

} // namespace nprt::app
