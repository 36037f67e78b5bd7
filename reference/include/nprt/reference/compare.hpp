#pragma once
// Pixel-by-pixel comparison of two renders of the same scene (compare issue's report fields).
// A pixel is covered where its primitive id is set; colours are compared on every pixel.

#include "nprt/raster/framebuffer.hpp"
#include "nprt/reference/explain.hpp"

#include <cstdint>
#include <vector>

namespace nprt::reference {

struct CompareMetrics {
  int width = 0, height = 0;
  std::size_t pixels = 0;
  std::size_t coveredA = 0, coveredB = 0;
  std::size_t coverageMismatch = 0; ///< covered by one image only
  std::size_t identicalPixels = 0;  ///< all four channels equal
  std::size_t within1Pixels = 0;    ///< every channel within 1
  std::size_t within2Pixels = 0;    ///< every channel within 2
  int maxChannelDiff = 0;
  double psnrDb = 0;              ///< over RGB; infinity when identical
  std::size_t primIdMismatch = 0; ///< covered by both, different primitive ids
  std::size_t depthMismatch = 0;  ///< the same primitive in both, D24 depths more than 2 steps apart
  long depthMaxSteps = 0;         ///< the largest D24 difference where both show the same primitive
};

/// Compares a (e.g. CPU) with b (e.g. GL); both need primitive ids. `diff` (optional) receives a
/// heat map of the largest channel difference (black = equal, then blue to red over 1..8+) with
/// coverage mismatches in magenta, bottom row first.
CompareMetrics compareImages(const raster::Framebuffer& a, const raster::Framebuffer& b,
                             std::vector<raster::Rgba8>* diff = nullptr);

/// The mismatches over a faded image, as ImageMagick's compare draws them (`nprt compare`'s
/// overlay.png, the viewer's split view): a faded towards white (a third of its colour left, its
/// lowlight), pixels that differ by more than 1 in a channel, or in primitive (`mismatches`), red
/// (#F1001E, its highlight), by exactly 1 orange. Bottom row first, as the framebuffers.
std::vector<raster::Rgba8> overlayImage(const raster::Framebuffer& a, const raster::Framebuffer& b,
                                        const std::vector<PixelMismatch>& mismatches = {});

} // namespace nprt::reference
