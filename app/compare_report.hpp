#pragma once
// What `nprt compare` writes besides its images and report.json: overlay.png (the mismatches over
// a faded image, as ImageMagick's compare draws them) and report.html (the images as labelled
// panels with zoom, pan and a flip, and every mismatched pixel with crops and the command that
// explains it).

#include "nprt/raster/framebuffer.hpp"
#include "nprt/reference/explain.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace nprt::app {

/// a faded towards white (a third of its colour left, ImageMagick's lowlight), pixels that differ
/// by more than 1 in a channel or in primitive red (#F1001E, its highlight), by exactly 1 orange.
/// Bottom row first, as the framebuffers.
std::vector<raster::Rgba8> overlayImage(const raster::Framebuffer& a, const raster::Framebuffer& b,
                                        const std::vector<reference::PixelMismatch>& mismatches);

/// The `nprt render ... --debug-pixel X,Y` command line that replays a pixel of this compare run:
/// the compare's own arguments (nprt's global options included) without --out, --backends and the
/// thresholds, with "{X},{Y}" for the pixel to be filled in.
std::string debugPixelCommand(const std::vector<std::string>& args, bool gl);

/// report.html for report.json's content `report` (its `mismatches` included); nameB is "gl" or "embree".
std::string compareHtml(const nlohmann::ordered_json& report, const std::string& nameB,
                        const std::string& debugCommand);

} // namespace nprt::app
