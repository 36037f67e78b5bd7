#pragma once
// A headless OpenGL 4.5 core context through EGL (ARCHITECTURE.md, "Notes on the Debian 12
// packages"): Mesa's surfaceless platform here (llvmpipe), or the device platform
// (EGL_EXT_platform_device) where an NVIDIA driver is present. No window, no config
// (EGL_KHR_no_config_context), rendering only into FBOs; libepoxy resolves the entry points.
//
// NPRT_GL_PLATFORM chooses: "surfaceless", "device", or unset (surfaceless, then device).

#include <string>

namespace nprt::reference {

class GlContext {
public:
  /// Creates the context and makes it current on this thread; throws nprt::Error with a one-line
  /// reason when no context can be made.
  GlContext();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  std::string renderer() const; ///< GL_RENDERER
  std::string version() const;  ///< GL_VERSION
  std::string platform() const { return platform_; }

private:
  void create();
  void release(); ///< the EGL context and display, once
  void* display_ = nullptr;
  void* context_ = nullptr;
  std::string platform_;
};

} // namespace nprt::reference
