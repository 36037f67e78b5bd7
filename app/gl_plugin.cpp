// libnprt_gl.so: the GL backend and the viewer behind gl_plugin.hpp's table.

#include "gl_plugin.hpp"

#include "nprt/core/error.hpp"
#include "nprt/reference/gl_context.hpp"
#include "nprt/reference/gl_renderer.hpp"
#include "nprt/viewer/viewer.hpp"

#include <exception>

namespace {
using nprt::app::GlPlugin;
using nprt::reference::GlContext;

void* openContext(std::string& error) {
  try {
    return new GlContext();
  } catch (const std::exception& e) {
    error = e.what();
    return nullptr;
  }
}
void closeContext(void* context) { delete static_cast<GlContext*>(context); }
void describe(const void* context, std::string& renderer, std::string& version, std::string& platform) {
  const auto* gl = static_cast<const GlContext*>(context);
  renderer = gl->renderer(), version = gl->version(), platform = gl->platform();
}
/// f() with its exception turned into `error` and false: exceptions do not cross the plugin's boundary.
template <class F> bool caught(std::string& error, const F& f) {
  try {
    f();
    return true;
  } catch (const std::exception& e) {
    error = e.what();
    return false;
  }
}
bool render(void* context, const nprt::shading::Scene& scene, nprt::raster::Framebuffer& out, std::string& error) {
  return caught(error, [&] { out = nprt::reference::renderGl(*static_cast<GlContext*>(context), scene); });
}
bool renderSamples(void* context, const nprt::shading::Scene& scene, std::vector<nprt::raster::Framebuffer>& out,
                   std::string& error) {
  return caught(error, [&] { out = nprt::reference::renderGlSamples(*static_cast<GlContext*>(context), scene); });
}
int view(const nprt::viewer::ViewerOptions& options, std::string& error, bool& usage) {
  usage = false;
  try {
    return nprt::viewer::runViewer(options);
  } catch (const nprt::UsageError& e) {
    error = e.what(), usage = true;
  } catch (const std::exception& e) {
    error = e.what();
  }
  return -1;
}

const GlPlugin kTable{nprt::app::kGlPluginAbi, openContext, closeContext, describe, render, renderSamples, view};
} // namespace

extern "C" [[gnu::visibility("default")]] const GlPlugin* nprt_gl_plugin() { return &kTable; }
