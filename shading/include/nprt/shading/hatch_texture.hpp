#pragma once
// The pencil style's 3D hatch texture, as in the report (§I.B.1, §II.B.1): L layers of S x S
// texels, white with full-width horizontal black lines on random rows. Layer k counted from the
// lightest (p = 1, the top, k = 0) holds 32 k (k + 1) / 2 lines: 0, 32, 96, 192, 320, ... (each
// layer adds 32 more lines than the one before it adds), capped at S. Layers nest: every line of
// a lighter layer is in each darker one (the rows are a prefix of one seeded permutation).
// Seeded with SplitMix64 and an explicit mapping (Fisher-Yates with a modulo), so the texture is
// the same on every machine and standard library.

#include "nprt/raster/texture.hpp"

#include <cstdint>

namespace nprt::shading {

struct HatchTextureParams {
  int size = 512;         ///< S: texels per side
  int layers = 6;         ///< L: tones, from p = 0 (darkest) to p = 1 (empty)
  std::uint64_t seed = 1; ///< which rows hold lines
};

/// Lines in the layer `k` steps darker than the lightest one.
int hatchLinesInLayer(int k, int size);

/// R8, S x S x L; slice z = 0 is the darkest (p = 0), slice L - 1 the empty one (p = 1).
raster::Texture makeHatchTexture(const HatchTextureParams& params = {});

} // namespace nprt::shading
