// The CPU backend's entry points: the baseline build of render_cpu_impl.hpp, and the choice
// between it and the AVX2 build (render_cpu_avx2.cpp) at run time (raster/simd.hpp).

#include "render_cpu_impl.hpp"

#include "nprt/raster/simd.hpp"
#include "nprt/shading/supersample.hpp"

#include "nprt/core/error.hpp"

namespace nprt::shading {

#if defined(NPRT_HAVE_AVX2_BUILD)
namespace avx2 {
void renderCpuIsa(const Scene& s, raster::Framebuffer& fb, raster::PixelTrace* trace, raster::DrawStats* stats,
                  raster::Framebuffer* const* moreSamples);
}
#endif

raster::Rgba8 primitiveIdRgba8(std::uint32_t id) {
  const glm::vec4 c = glsl::primitiveIdColour(id);
  return {raster::toUnorm8(c.r), raster::toUnorm8(c.g), raster::toUnorm8(c.b), raster::toUnorm8(c.a)};
}

namespace detail {
// memory.cpp's draw part: per vertex for indexed draws (draw.hpp's stage 1), and a batch of
// setup records with their bins (DrawState::batchChunks chunks).
std::uint64_t drawBytes(Style style, std::size_t vertexCount, std::size_t triangles) {
  using U = std::uint64_t;
  const U batch = std::min<U>(triangles, U{raster::DrawState{}.batchChunks} * raster::kChunkPrimitives);
  switch (style) {
#define NPRT_STYLE_BYTES(e, name, varyings, vertex, fragment, flags)                                                   \
  case Style::e: {                                                                                                     \
    constexpr int n = static_cast<int>(sizeof(glsl::varyings) / sizeof(float));                                        \
    /* a hatching style's corners: the mesh's own vertices go through the vertex stage */                              \
    const U perVertex = sizeof(raster::ClipVertex<n>) + sizeof(raster::ProjectedVertex) + sizeof(std::uint32_t);       \
    return vertexCount * perVertex + batch * (sizeof(raster::SetupTriangle<n>) + 2 * sizeof(U));                       \
  }
    NPRT_STYLES(NPRT_STYLE_BYTES)
#undef NPRT_STYLE_BYTES
  }
  return 0;
}
} // namespace detail

namespace {
/// The frame into fb, and with multisampling its samples 1, 2, 3 into moreSamples (draw.hpp).
void renderIsa(const Scene& s, raster::Framebuffer& fb, raster::PixelTrace* trace, raster::DrawStats* stats,
               raster::Framebuffer* const* moreSamples) {
#if defined(NPRT_HAVE_AVX2_BUILD)
  if (raster::simdActive()) return avx2::renderCpuIsa(s, fb, trace, stats, moreSamples);
#endif
  base::renderCpuIsa(s, fb, trace, stats, moreSamples);
}
} // namespace

raster::Framebuffer renderCpu(const Scene& s, PrimitiveIds ids) {
  raster::Framebuffer fb(s.width, s.height, raster::DepthFormat::D24, ids == PrimitiveIds::Keep);
  renderCpu(s, fb);
  return fb;
}

void renderCpu(const Scene& s, raster::Framebuffer& fb, raster::PixelTrace* trace, raster::DrawStats* stats) {
  if (s.samples == 1) return renderIsa(s, fb, trace, stats, nullptr);
  if (trace) throw Error("a pixel trace follows one sample a pixel: not with multisampling");
  // Sample 0 into fb itself (its depth and primitive ids are the resolved frame's), the others
  // into buffers kept between frames (fresh pages would cost more than the samples' rendering).
  thread_local std::vector<raster::Framebuffer> others;
  if (others.size() != static_cast<std::size_t>(s.samples - 1) || others[0].width() != fb.width() ||
      others[0].height() != fb.height() || others[0].depthFormat() != fb.depthFormat() ||
      others[0].hasPrimitiveIds() != fb.hasPrimitiveIds()) {
    others.clear();
    for (int k = 1; k < s.samples; ++k)
      others.emplace_back(fb.width(), fb.height(), fb.depthFormat(), fb.hasPrimitiveIds());
  }
  raster::Framebuffer* targets[3] = {&others[0], &others[1], &others[2]};
  renderIsa(s, fb, nullptr, stats, targets);
  resolveMultisampleInto(fb, others);
}

std::vector<raster::Framebuffer> renderCpuSamples(const Scene& s, PrimitiveIds ids) {
  if (s.samples != 4) throw Error("renderCpuSamples: a scene of 4 samples a pixel expected");
  std::vector<raster::Framebuffer> samples;
  for (int k = 0; k < 4; ++k)
    samples.emplace_back(s.width, s.height, raster::DepthFormat::D24, ids == PrimitiveIds::Keep);
  raster::Framebuffer* targets[3] = {&samples[1], &samples[2], &samples[3]};
  renderIsa(s, samples[0], nullptr, nullptr, targets);
  return samples;
}

} // namespace nprt::shading
