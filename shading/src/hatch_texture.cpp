#include "nprt/shading/hatch_texture.hpp"

#include "nprt/core/random.hpp"

#include <algorithm>
#include <numeric>
#include <vector>

namespace nprt::shading {

int hatchLinesInLayer(int k, int size) { return std::min(size, 16 * k * (k + 1)); }

raster::Texture makeHatchTexture(const HatchTextureParams& p) {
  const int S = p.size, L = p.layers;
  std::vector<int> rows(static_cast<std::size_t>(S));
  std::iota(rows.begin(), rows.end(), 0);
  SplitMix64 random{p.seed};
  for (int i = S - 1; i > 0; --i) // Fisher-Yates, explicit mapping to [0, i]
    std::swap(rows[static_cast<std::size_t>(i)],
              rows[static_cast<std::size_t>(random.next() % static_cast<std::uint64_t>(i + 1))]);
  std::vector<std::uint8_t> texels(static_cast<std::size_t>(S) * S * L, 255);
  for (int z = 0; z < L; ++z) {
    const int k = L - 1 - z; // steps darker than the lightest layer
    for (int n = 0; n < hatchLinesInLayer(k, S); ++n) {
      const std::size_t row = static_cast<std::size_t>(rows[static_cast<std::size_t>(n)]);
      std::fill_n(texels.begin() + static_cast<std::ptrdiff_t>((static_cast<std::size_t>(z) * S + row) * S), S,
                  std::uint8_t{0});
    }
  }
  return raster::Texture(raster::TextureTarget::Tex3D, raster::TextureFormat::R8, S, S, L, std::move(texels));
}

} // namespace nprt::shading
