#pragma once
// The resolve of a supersampled render (SceneOptions::supersample): each pixel of the final image
// the box filter of its N x N samples, in linear light. The colour buffer holds sRGB-encoded
// values (nprt writes them to PNG as they are), so the samples are decoded with the sRGB transfer
// function (IEC 61966-2-1), weighted by their alpha (a transparent background's samples add no
// colour), averaged, and encoded again: an edge half covered by a black line on white paper is
// then half as bright as the paper, as it would look, where averaging the encoded values would
// make it darker (0.5 encoded is 0.21 of the light) and the lines look heavier than their width.
// The depth of a pixel is its nearest sample's; the resolved image has no primitive ids.

#include "nprt/raster/framebuffer.hpp"

#include <glm/vec4.hpp>

#include <span>
#include <vector>

namespace nprt::shading {

/// `samples` (width and height multiples of n, n >= 1) resolved to width / n x height / n; with
/// n = 1, `samples` itself (moved in and out, not copied).
raster::Framebuffer resolveSupersample(raster::Framebuffer samples, int n);
/// The same resolve's colours at 16 bits (bottom row first): the averages rounded to 1/65535
/// instead of 1/255. With n = 1, each 8-bit value widened exactly (v x 257).
std::vector<raster::Rgba16> resolveSupersample16(const raster::Framebuffer& samples, int n);

/// The resolve of a multisampled render (SceneOptions::samples; one framebuffer per sample, all
/// of one size), as glBlitFramebuffer from a multisampled RGBA8 buffer does it on llvmpipe: per
/// channel the mean of the samples' stored values (GL resolves a linear RGBA8 buffer without
/// regard to sRGB), in float, rounded to nearest. Depth and primitive ids are sample 0's.
raster::Framebuffer resolveMultisample(const std::vector<raster::Framebuffer>& samples);
/// The same in place: `first`'s colours (sample 0's) replaced by the resolve of it and `others`
/// (samples 1, 2, 3), its depth and primitive ids kept.
void resolveMultisampleInto(raster::Framebuffer& first, std::span<const raster::Framebuffer> others);

/// The resolved image as an image file's straight alpha wants it: over a transparent black
/// background (`--background none`) the resolve's colours are those of the covered samples
/// times their share (the transparent ones add black: premultiplied by alpha), so each colour is
/// divided by its alpha, rounded to nearest, and a pixel half covered by orange is orange at half
/// alpha rather than a darker orange. A no-op unless `samples` > 1 and `background` is (0, 0, 0, 0).
void straightenAlpha(raster::Framebuffer& fb, int samples, const glm::vec4& background);

} // namespace nprt::shading
