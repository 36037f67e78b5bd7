#pragma once
// The OpenGL backend: renders a shading::Scene with real OpenGL into an FBO (RGBA8 colour,
// DEPTH_COMPONENT24, and an R32UI attachment written from gl_PrimitiveID) and reads it back into
// the CPU backend's Framebuffer type, so that the two can be compared pixel by pixel.

#include "nprt/raster/framebuffer.hpp"
#include "nprt/shading/scene.hpp"

#include <array>
#include <memory>
#include <vector>

namespace nprt::reference {

class GlContext;

/// Frame timing: after the first frame, `frames` more (clear, draw, glFinish), median in ms.
struct GlTiming {
  int frames = 0;
  double medianMs = 0;
};

/// The GL backend as an object, for callers that draw many frames (the viewer): the scene's
/// buffers, hatch texture and programs made once by upload(), frames drawn by draw() into the
/// renderer's FBO with the scene's current camera, light and lines. Needs a current OpenGL 4.5
/// core context (GlContext, or a window's); every GL object is released with the renderer.
class GlRenderer {
public:
  GlRenderer();
  ~GlRenderer();
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  /// The mesh, the style's program and texture (again when the mesh, style or estimator changes).
  void upload(const shading::Scene& scene);
  /// One frame at scene.width x scene.height into the FBO (multisampled: resolved too); throws
  /// nprt::Error on a GL failure.
  void draw(const shading::Scene& scene);
  /// The last frame: colour, D24 depth and primitive ids, bottom row first; multisampled, the
  /// colour draw() resolved by glBlitFramebuffer, depth and primitive ids sample 0's.
  raster::Framebuffer readBack() const;
  /// A multisampled frame's samples, one framebuffer each (as renderCpuSamples gives them).
  std::vector<raster::Framebuffer> readSamples() const;
  /// The FBO's sample positions in the pixel (glGetMultisamplefv(GL_SAMPLE_POSITION)), in sample
  /// order; one entry, the centre, without multisampling.
  std::vector<std::array<float, 2>> samplePositions() const;
  /// The FBO's name (for glBlitFramebuffer), 0 before the first draw.
  unsigned framebuffer() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Renders `scene` with the current context. Throws nprt::Error on a GL failure.
raster::Framebuffer renderGl(GlContext& context, const shading::Scene& scene, GlTiming* timing = nullptr);
/// A multisampled scene's samples rendered with the current context (GlRenderer::readSamples).
std::vector<raster::Framebuffer> renderGlSamples(GlContext& context, const shading::Scene& scene);

} // namespace nprt::reference
