#pragma once
// Rendered images side by side with their labels, as one PNG (the labels in DejaVu Sans from
// fonts-dejavu-core, by OpenImageIO opened on demand: imageio/oiio_plugin.hpp). The benchmarks' plots
// are matplotlib's (python/nprt/plots.py).

#include "nprt/raster/framebuffer.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace nprt::study {

/// Images side by side, `columns` per row, each with its label above it, under a title.
struct Tile {
  std::string label;
  const raster::Framebuffer* image;
};
void writeMontage(const std::filesystem::path& path, const std::string& title, const std::vector<Tile>& tiles,
                  int columns);

} // namespace nprt::study
