#pragma once
// A tonal art map (Praun, Hoppe, Webb and Finkelstein, "Real-Time Hatching", SIGGRAPH 2001, §3):
// a sequence of hatching tones, each a mip chain of toroidal images, whose strokes nest as the
// paper's do (§3.2), placed evenly:
//  - tones nest: a darker tone holds every stroke of the lighter ones;
//  - levels nest: a stroke of a coarse level is in every finer level too, drawn with the same
//    width in texels at every level, so strokes keep their width on screen at any distance;
//  - each direction's strokes come in one order that every tone at every level takes a prefix
//    of: rows across the tile at the golden-ratio sequence's heights (every prefix of it leaves
//    gaps of at most three lengths, in ratio phi: the three-gap theorem), each row strokes laid
//    end to end; each level takes the next strokes until its mean tone is as close as it gets to
//    the tone's target.
// Tones 1-3 are single hatching (strokes along s, the texture's horizontal), tones 4-6 add
// strokes along t (cross-hatching). Strokes look drawn (Sousa and Buchanan 1999; the report's
// Fig. 10): they taper in width and pressure towards both ends, bend slightly, vary in length,
// angle and pressure, and lay graphite on a paper's tooth by an observational model after Sousa
// and Buchanan ("Observational models of graphite pencil materials", Computer Graphics Forum
// 19(1), 2000): the paper a height field, the pencil's grade its softness, which sets how deep
// into the tooth the lead reaches at a pressure, how much of the tooth's room one pass fills, and
// how dark a tooth full of graphite is; each pass fills a share of the room left (layering:
// strokes over strokes darken less and less, never past the grade's blackest). Light pressure
// (a stroke's tapered ends) marks the tooth's peaks alone, so the grain shows; hard leads stay
// grey and grainy, soft ones go dark and smooth. All of it is seeded (SplitMix64, an explicit
// mapping): the same map on every machine.
//
// Tone k's target mean intensity is 1 - (k / 6) (1 - darkest) b / b(8B), b the grade's blackest:
// tone 0 is the white paper itself, and a harder pencil's darkest tone is lighter.
// Strokes stay crisp while the tone varies between two tones (threshold textures: Webb, Praun,
// Finkelstein and Hoppe, "Fine tone control in hardware hatching", NPAR 2002): each texel of
// tone k holds, besides its intensity, the threshold at which tone k's strokes over it appear,
// the middle of its stroke's share of the tone's darkening at that level, so that a tone between
// k - 1 and k draws the strokes whose thresholds it has passed, each at full darkness, and the mean
// tone still rises evenly.
// The texture (for styles.glsl's tamFragment): RGBA8, a 2D array of six layers, layer k - 1 holding
// tone k - 1's intensity in R, tone k's in G, tone k's thresholds in B and 1 in A (the drawn
// levels: thresholds apply), with its full mip chain; the levels coarser than the drawn ones are
// box-filtered from the coarsest drawn level, with A = 0 (no strokes of their own to threshold:
// the two tones blend linearly) and B = 1/2.

#include "nprt/raster/texture.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace nprt::shading {

/// Pencil grades, hardest first: 6H .. H, F, HB, B .. 8B (grade index 0 .. 15).
inline constexpr int kPencilGrades = 16;
/// The index of a grade's name ("2B"); throws nprt::UsageError naming the grades otherwise.
int parsePencilGrade(const std::string& name);
std::string pencilGradeName(int grade);

/// The graphite model's constants for a grade (Sousa and Buchanan 2000's observations, as
/// proportions: softness s = grade / 15 from 6H to 8B).
struct Graphite {
  float reach;    ///< how far below the paper's peaks the lead touches at full pressure (0 .. 1 of a unit tooth)
  float fill;     ///< share of a tooth's remaining room one full-contact pass fills
  float blackest; ///< darkness of a tooth full of graphite
  static Graphite ofGrade(int grade);
  /// A texel's intensity after one pass of the lead: coverage `cover`, pressure `pressure`, over
  /// paper of height `height` (1 at the peaks, 1 - depth in the deepest valleys).
  float apply(float intensity, float cover, float pressure, float height) const;
};

struct TamParams {
  int size = 256; ///< texels per side of the finest level (a power of two, 16 .. 2048)
  /// Levels drawn with strokes: size, size / 2, ... (fewer if under 8 texels). Four: at 16 texels
  /// one stroke is some 0.08 of a tone, so a fifth level's mean missed its target by up to half
  /// that, seed by seed, and far renders' tone followed the seed (0.04 between seeds on the horse).
  int drawnLevels = 4;
  float darkest = 0.15F;    ///< the darkest tone's target mean intensity
  float strokeWidth = 2.4F; ///< texels, at every drawn level
  std::uint64_t seed = 1;
  int grade = 9;           ///< the pencil's grade (2B: parsePencilGrade)
  float tooth = 4.0F;      ///< the paper's grain size, in texels of the finest level (1 .. 32)
  float toothDepth = 0.5F; ///< how deep its valleys lie below its peaks, 0 (smooth) .. 1
  bool operator==(const TamParams&) const = default;
};

inline constexpr int kTamTones = 6; ///< dark tones; styles.glsl's kTamTones, and the texture's layers

struct TamStroke {
  float cx, cy;    ///< centre, in [0, 1)^2 of the tile
  float length;    ///< in tile widths
  float angle;     ///< radians from the stroke's axis (s, or t when `alongT`)
  float bend;      ///< bow at the middle, in tile widths
  float pressure;  ///< darkness at the middle, 0 .. 1
  bool alongT;     ///< cross-hatching stroke
  int tone, level; ///< where it was first drawn (it is in every darker tone and finer level)
};

struct TonalArtMap {
  TamParams params;
  /// images[tone][level]: intensities in [0, 1] (1 is white paper), levels 0 .. drawnLevels - 1,
  /// level l being (size >> l)^2 texels, row-major; tone 0 is all white.
  std::vector<std::vector<std::vector<float>>> images;
  /// thresholds[tone - 1][level]: for tones 1 .. 6, each texel's threshold in [0, 1] (above).
  std::vector<std::vector<std::vector<float>>> thresholds;
  std::vector<TamStroke> strokes; ///< in the order chosen
  float target(int tone) const;
  int levelSize(int level) const { return params.size >> level; }
  float mean(int tone, int level) const;
  /// The gaps between strokes along t (single hatching's), as runs of paper (intensity >= 0.75)
  /// between marks in each column: their coefficient of variation (NaN with fewer than two).
  float gapVariation(int tone, int level) const;
  /// Along the same columns, the mean run of paper plus the mean run of marks (intensity < 0.75)
  /// over the mean run of marks: the strokes' spacing over their width (NaN without both).
  float spacingOverWidth(int tone, int level) const;
  /// The texture described above (texels rounded to nearest).
  raster::Texture texture() const;
};

/// Builds the map; throws nprt::UsageError on parameters outside the ranges above.
TonalArtMap makeTonalArtMap(const TamParams& params = {});

/// The texture of makeTonalArtMap(params), built once per distinct params and kept (thread-safe):
/// the viewer and a batch of renders pay for the map once. The default map is built in to the
/// programs that render (drawn at build time: shading/tools/make_tam.cpp); others come from the
/// disk cache or are drawn.
std::shared_ptr<const raster::Texture> tonalArtMapTexture(const TamParams& params = {});

/// Whether this program has the default map built in (nprt and the Python module do).
bool tonalArtMapBuiltIn();

/// A texture's levels as bytes (each: width, height, depth, then its texels): the disk cache's and
/// the built-in map's format.
std::string tonalArtMapBytes(const raster::Texture& texture);

} // namespace nprt::shading
