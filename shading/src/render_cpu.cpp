// The CPU backend's entry points: the baseline build of render_cpu_impl.hpp, and the choice
// between it and the AVX2 build (render_cpu_avx2.cpp) at run time (raster/simd.hpp).

#include "render_cpu_impl.hpp"

#include "nprt/raster/simd.hpp"

namespace nprt::shading {

#if defined(NPRT_HAVE_AVX2_BUILD)
namespace avx2 {
void renderCpuIsa(const Scene& s, raster::Framebuffer& fb, raster::PixelTrace* trace, raster::DrawStats* stats);
}
#endif

raster::Rgba8 primitiveIdRgba8(std::uint32_t id) {
  const glm::vec4 c = glsl::primitiveIdColour(id);
  return {raster::toUnorm8(c.r), raster::toUnorm8(c.g), raster::toUnorm8(c.b), raster::toUnorm8(c.a)};
}

raster::Framebuffer renderCpu(const Scene& s) {
  raster::Framebuffer fb(s.width, s.height, raster::DepthFormat::D24, true);
  renderCpu(s, fb);
  return fb;
}

void renderCpu(const Scene& s, raster::Framebuffer& fb, raster::PixelTrace* trace, raster::DrawStats* stats) {
#if defined(NPRT_HAVE_AVX2_BUILD)
  if (raster::simdActive()) return avx2::renderCpuIsa(s, fb, trace, stats);
#endif
  base::renderCpuIsa(s, fb, trace, stats);
}

} // namespace nprt::shading
