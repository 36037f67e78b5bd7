#include "nprt/reference/gl_context.hpp"

#include "nprt/core/error.hpp"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstdlib>
#include <cstring>
#include <vector>

namespace nprt::reference {

namespace {
std::string eglErrorName() {
  const EGLint e = eglGetError();
  switch (e) {
  case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
  case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
  case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
  case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
  case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
  case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
  case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
  case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
  case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
  default: return "EGL error " + std::to_string(e);
  }
}

bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

EGLDisplay surfacelessDisplay(std::string& why) {
  if (!hasExtension(eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS), "EGL_MESA_platform_surfaceless")) {
    why = "EGL_MESA_platform_surfaceless is not available";
    return EGL_NO_DISPLAY;
  }
  EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (d == EGL_NO_DISPLAY) why = "no surfaceless EGL display (" + eglErrorName() + ")";
  return d;
}

EGLDisplay deviceDisplay(std::string& why) {
  if (!hasExtension(eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS), "EGL_EXT_platform_device")) {
    why = "EGL_EXT_platform_device is not available";
    return EGL_NO_DISPLAY;
  }
  EGLint n = 0;
  eglQueryDevicesEXT(0, nullptr, &n);
  std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(std::max(n, 0)));
  if (n <= 0 || !eglQueryDevicesEXT(n, devices.data(), &n)) {
    why = "no EGL device";
    return EGL_NO_DISPLAY;
  }
  for (EGLDeviceEXT dev : devices) {
    EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, dev, nullptr);
    if (d != EGL_NO_DISPLAY && eglInitialize(d, nullptr, nullptr)) return d;
  }
  why = "no EGL device display could be initialised (" + eglErrorName() + ")";
  return EGL_NO_DISPLAY;
}
} // namespace

GlContext::GlContext() {
  try {
    create();
  } catch (...) {
    release(); // the destructor does not run for a constructor that throws; its members are destroyed once
    throw;
  }
}

void GlContext::create() {
  const char* env = std::getenv("NPRT_GL_PLATFORM");
  const std::string want = env ? env : "";
  if (!want.empty() && want != "surfaceless" && want != "device")
    throw Error("NPRT_GL_PLATFORM: expected surfaceless or device, found '" + want + "'");
  std::string why;
  EGLDisplay d = EGL_NO_DISPLAY;
  if (want.empty() || want == "surfaceless") {
    d = surfacelessDisplay(why);
    if (d != EGL_NO_DISPLAY && !eglInitialize(d, nullptr, nullptr)) {
      why = "eglInitialize failed on the surfaceless display (" + eglErrorName() + ")";
      d = EGL_NO_DISPLAY;
    }
    platform_ = "surfaceless";
  }
  if (d == EGL_NO_DISPLAY && (want.empty() || want == "device")) {
    std::string why2;
    d = deviceDisplay(why2);
    why = why.empty() ? why2 : why + "; " + why2;
    platform_ = "device";
  }
  if (d == EGL_NO_DISPLAY) throw Error("no OpenGL context: " + why);
  display_ = d;
  if (!hasExtension(eglQueryString(d, EGL_EXTENSIONS), "EGL_KHR_no_config_context") ||
      !hasExtension(eglQueryString(d, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context"))
    throw Error("no OpenGL context: EGL_KHR_no_config_context or EGL_KHR_surfaceless_context is missing");
  if (!eglBindAPI(EGL_OPENGL_API)) throw Error("no OpenGL context: eglBindAPI(EGL_OPENGL_API) failed");
  const EGLint attribs[] = {
      EGL_CONTEXT_MAJOR_VERSION,           4,       EGL_CONTEXT_MINOR_VERSION, 5, EGL_CONTEXT_OPENGL_PROFILE_MASK,
      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  EGLContext c = eglCreateContext(d, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
  if (c == EGL_NO_CONTEXT)
    throw Error("no OpenGL context: eglCreateContext for 4.5 core failed (" + eglErrorName() + ")");
  context_ = c;
  if (!eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, c))
    throw Error("no OpenGL context: eglMakeCurrent failed (" + eglErrorName() + ")");
}

GlContext::~GlContext() { release(); }

void GlContext::release() {
  if (display_) {
    // Terminated once: a second call finds display_ cleared.
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_) eglDestroyContext(display_, context_);
    eglTerminate(display_);
    eglReleaseThread(); // frees the thread's EGL state, which eglTerminate keeps
    display_ = context_ = nullptr;
  }
}

std::string GlContext::renderer() const { return reinterpret_cast<const char*>(glGetString(GL_RENDERER)); }
std::string GlContext::version() const { return reinterpret_cast<const char*>(glGetString(GL_VERSION)); }

} // namespace nprt::reference
