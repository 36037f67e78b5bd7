#pragma once
// What `nprt compare` writes besides its images and report.json: report.html (the images as labelled
// panels with zoom, pan and a flip, and every mismatched pixel with crops and the command that
// explains it).

#include "nprt/raster/framebuffer.hpp"
#include "nprt/reference/explain.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace nprt::app {

/// The `nprt render ... --debug-pixel X,Y` command line that replays a pixel of this compare run:
/// the compare's own arguments (nprt's global options included) without --out, --backends and the
/// thresholds, with "{X},{Y}" for the pixel to be filled in.
std::string debugPixelCommand(const std::vector<std::string>& args, bool gl);

/// report.html for report.json's content `report` (its `mismatches` included); nameB is "gl" or "embree".
std::string compareHtml(const nlohmann::ordered_json& report, const std::string& nameB,
                        const std::string& debugCommand);

} // namespace nprt::app
