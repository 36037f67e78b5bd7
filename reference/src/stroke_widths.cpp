#include "nprt/reference/stroke_widths.hpp"

#include <algorithm>
#include <cstddef>

namespace nprt::reference {

std::vector<float> strokeWidths(const LineDrawing& drawing, LineWidths widths, float width) {
  std::vector<float> measure;
  for (const auto& p : drawing.paths) {
    double sum = 0;
    for (float z : p.depths) sum += z;
    measure.push_back(widths == LineWidths::Curvature ? p.curvature
                      : p.depths.empty()              ? 1.0F
                                                      : static_cast<float>(sum / p.depths.size()));
  }
  float median = 1.0F;
  if (!measure.empty()) {
    std::vector<float> sorted = measure;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    median = sorted[sorted.size() / 2];
  }
  std::vector<float> out;
  for (std::size_t i = 0; i < drawing.paths.size(); ++i) {
    float scale = 1.0F;
    if (widths == LineWidths::Depth && measure[i] > 0) scale = median / measure[i];
    if (widths == LineWidths::Curvature && median > 0) scale = measure[i] / median;
    out.push_back(width * std::clamp(scale, 0.5F, 2.0F));
  }
  return out;
}

} // namespace nprt::reference
