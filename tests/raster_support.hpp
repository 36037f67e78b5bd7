#pragma once
// Shaders and helpers for the raster tests: positions given directly in clip space or window space.

#include "nprt/core/random.hpp"
#include "nprt/raster/draw.hpp"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace nprt::test {

/// Pass-through vertex shader over clip-space positions; N varyings read per vertex.
template <int N> struct ClipShader {
  static constexpr int kVaryings = N;
  static constexpr bool kMayDiscard = false;
  const std::vector<glm::vec4>* positions;
  const std::vector<std::array<float, (N > 0 ? N : 1)>>* varyings = nullptr;
  std::vector<int>* counts = nullptr; // per-pixel fragment counter, when set
  int width = 0;

  void vertex(std::uint32_t i, glm::vec4& pos, float* out) const {
    pos = (*positions)[i];
    for (int k = 0; k < N; ++k) out[k] = (*varyings)[i][k];
  }
  std::uint8_t fragment(const raster::FragmentQuad<N>& q, glm::vec4 (&c)[4]) const {
    for (int l = 0; l < 4; ++l) {
      c[l] = glm::vec4(N > 0 ? q.varying[0][l] : 1.0F, N > 1 ? q.varying[1][l] : 1.0F, N > 2 ? q.varying[2][l] : 1.0F,
                       1.0F);
      if (counts && (q.coverage & (1u << l)))
        ++(*counts)[static_cast<std::size_t>(q.fragCoordY[l]) * width + static_cast<std::size_t>(q.fragCoordX[l])];
    }
    return 0xF;
  }
};

/// Window coordinates (x, y in pixels, z in [0, 1]) to clip space with w = 1 for a W x H viewport.
inline glm::vec4 fromWindow(double x, double y, double z, int w, int h) {
  return {static_cast<float>(2.0 * x / w - 1.0), static_cast<float>(2.0 * y / h - 1.0),
          static_cast<float>(2.0 * z - 1.0), 1.0F};
}

/// Draws triangles with depth test off and counts fragments per pixel.
inline std::vector<int> coverageCounts(int w, int h, const std::vector<glm::vec4>& pos,
                                       const std::vector<std::uint32_t>& idx,
                                       raster::CullMode cull = raster::CullMode::None) {
  raster::Framebuffer fb(w, h);
  std::vector<int> counts(static_cast<std::size_t>(w) * h, 0);
  ClipShader<0> s{&pos, nullptr, &counts, w};
  raster::DrawState st;
  st.depthTest = false;
  st.cull = cull;
  raster::drawTriangles(fb, st, s, static_cast<std::uint32_t>(pos.size()), idx);
  return counts;
}

using Rng = SplitMix64;

} // namespace nprt::test
