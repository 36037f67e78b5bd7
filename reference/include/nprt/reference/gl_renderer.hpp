#pragma once
// The OpenGL backend: renders a shading::Scene with real OpenGL into an FBO (RGBA8 colour,
// DEPTH_COMPONENT24, and an R32UI attachment written from gl_PrimitiveID) and reads it back into
// the CPU backend's Framebuffer type, so that the two can be compared pixel by pixel.

#include "nprt/raster/framebuffer.hpp"
#include "nprt/shading/scene.hpp"

namespace nprt::reference {

class GlContext;

/// Frame timing: after the first frame, `frames` more (clear, draw, glFinish), median in ms.
struct GlTiming {
  int frames = 0;
  double medianMs = 0;
};

/// Renders `scene` with the current context. Throws nprt::Error on a GL failure.
raster::Framebuffer renderGl(GlContext& context, const shading::Scene& scene, GlTiming* timing = nullptr);

} // namespace nprt::reference
