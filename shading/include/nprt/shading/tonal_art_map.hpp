#pragma once
// A tonal art map (Praun, Hoppe, Webb and Finkelstein, "Real-Time Hatching", SIGGRAPH 2001, §3):
// a sequence of hatching tones, each a mip chain of toroidal images, built by the paper's stroke
// selection so that
//  - tones nest: a darker tone holds every stroke of the lighter ones (§3.2);
//  - levels nest: a stroke added to a coarse level is in every finer level too, drawn with the
//    same width in texels at every level, so strokes keep their width on screen at any distance;
//  - each stroke is the best of several random candidates: the one that darkens the most per
//    unit of its own ink over every level it enters, less the darkness across the strokes at its
//    centre blurred over a third of the tone's even spacing (so it lands in the widest gap: void
//    and cluster), each candidate first moved across its direction, within half that spacing, to
//    where that blurred darkness along it is least (the middle of its gap); each level takes
//    strokes until its mean tone is as close as it gets to the tone's target.
// Tones 1-3 are single hatching (strokes along s, the texture's horizontal), tones 4-6 add
// strokes along t (cross-hatching). Strokes look drawn (Sousa and Buchanan 1999; the report's
// Fig. 10): they taper in width and pressure towards both ends, bend slightly, vary in length,
// angle and pressure, and deposit graphite by a paper grain. All of it is seeded (SplitMix64, an
// explicit mapping): the same map on every machine.
//
// Stroke k's ink at a texel: coverage x pressure (tapering to 0.4 of it at the ends) x
// (0.7 + 0.3 grain); intensity multiplies by (1 - ink).
// Tone k's target mean intensity is 1 - (k / 6) (1 - darkest): tone 0 is the white paper itself.
// The texture (for styles.glsl's tamFragment): RGBA8, a 2D array of two layers, layer 0 holding
// tones 0-3 in R, G, B, A and layer 1 tones 3-6, with its full mip chain; the levels coarser than
// the drawn ones are box-filtered from the coarsest drawn level.

#include "nprt/raster/texture.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace nprt::shading {

struct TamParams {
  int size = 256; ///< texels per side of the finest level (a power of two, 16 .. 2048)
  /// Levels drawn with strokes: size, size / 2, ... (fewer if under 8 texels). Four: at 16 texels
  /// one stroke is some 0.08 of a tone, so a fifth level's mean missed its target by up to half
  /// that, seed by seed, and far renders' tone followed the seed (0.04 between seeds on the horse).
  int drawnLevels = 4;
  float darkest = 0.15F;    ///< the darkest tone's target mean intensity
  float strokeWidth = 2.4F; ///< texels, at every drawn level
  int candidates = 48;      ///< random strokes tried for each one added
  std::uint64_t seed = 1;
};

inline constexpr int kTamTones = 6; ///< dark tones; styles.glsl's kTamTones and its two layers

struct TamStroke {
  float cx, cy;    ///< centre, in [0, 1)^2 of the tile
  float length;    ///< in tile widths
  float angle;     ///< radians from the stroke's axis (s, or t when `alongT`)
  float bend;      ///< bow at the middle, in tile widths
  float pressure;  ///< darkness at the middle, 0 .. 1
  bool alongT;     ///< cross-hatching stroke
  int tone, level; ///< where it was chosen (it is in every darker tone and finer level)
};

struct TonalArtMap {
  TamParams params;
  /// images[tone][level]: intensities in [0, 1] (1 is white paper), levels 0 .. drawnLevels - 1,
  /// level l being (size >> l)^2 texels, row-major; tone 0 is all white.
  std::vector<std::vector<std::vector<float>>> images;
  std::vector<TamStroke> strokes; ///< in the order chosen
  float target(int tone) const { return 1.0F - static_cast<float>(tone) / kTamTones * (1.0F - params.darkest); }
  int levelSize(int level) const { return params.size >> level; }
  float mean(int tone, int level) const;
  /// The gaps between strokes along t (single hatching's), as runs of paper (intensity >= 0.75)
  /// between marks in each column: their coefficient of variation (NaN with fewer than two).
  float gapVariation(int tone, int level) const;
  /// The texture described above (texels rounded to nearest).
  raster::Texture texture() const;
};

/// Builds the map; throws nprt::UsageError on parameters outside the ranges above.
TonalArtMap makeTonalArtMap(const TamParams& params = {});

/// The texture of makeTonalArtMap(params), built once per distinct params and kept (thread-safe):
/// the viewer and a batch of renders pay for the map once.
std::shared_ptr<const raster::Texture> tonalArtMapTexture(const TamParams& params = {});

} // namespace nprt::shading
