#pragma once
// Small plots as PNG with OpenImageIO's ImageBufAlgo (render_line, render_box, render_text;
// DejaVu Sans from fonts-dejavu-core): log-log line charts and horizontal bar charts.

#include "nprt/raster/framebuffer.hpp"

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace nprt::study {

struct Series {
  std::string name;
  std::array<float, 3> colour;
  std::vector<std::pair<double, double>> points; ///< (x, y), both > 0 on log axes
};

/// A log-log chart with decade grid lines, labelled axes and a legend; written atomically.
void writeLogLogPlot(const std::filesystem::path& path, const std::string& title, const std::string& xLabel,
                     const std::string& yLabel, const std::vector<Series>& series);

/// Horizontal bars (label, value) on a linear axis from 0, or on a log axis with decade grid
/// lines (for values spanning decades, like estimator speeds).
void writeBarPlot(const std::filesystem::path& path, const std::string& title, const std::string& xLabel,
                  const std::vector<std::pair<std::string, double>>& bars, bool logarithmic = false);

/// Images side by side, `columns` per row, each with its label above it, under a title.
struct Tile {
  std::string label;
  const raster::Framebuffer* image;
};
void writeMontage(const std::filesystem::path& path, const std::string& title, const std::vector<Tile>& tiles,
                  int columns);

} // namespace nprt::study
