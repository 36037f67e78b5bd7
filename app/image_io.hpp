#pragma once
// Image files, with OpenImageIO, only here at the edge (ARCHITECTURE.md). Written to a temporary
// name in the same folder and renamed, so that a failure never leaves a truncated file behind.

#include "nprt/raster/framebuffer.hpp"

#include <filesystem>
#include <vector>

namespace nprt::app {

/// RGBA8 pixels, bottom row first (GL's order); flipped once here, to top row first.
void writeImage(const std::filesystem::path& path, int width, int height, const std::vector<raster::Rgba8>& pixels);

inline void writeImage(const std::filesystem::path& path, const raster::Framebuffer& fb) {
  writeImage(path, fb.width(), fb.height(), fb.colours());
}

/// Writes `text` to `path` atomically.
void writeText(const std::filesystem::path& path, const std::string& text);

} // namespace nprt::app
