#pragma once
// The curvature style's legend: its colour bar with the values at the ends and the middle, drawn
// into the image's right margin by `nprt render` (the images compared by `nprt compare` have none).

#include "nprt/raster/framebuffer.hpp"
#include "nprt/shading/scene.hpp"

#include <vector>

namespace nprt::app {

/// The colours of fb (the scene's image, bottom row first) with the legend of a curvature scene
/// drawn in; fb itself, whose depth and primitive ids go with its colours, is left as it is.
std::vector<raster::Rgba8> withCurvatureLegend(const raster::Framebuffer& fb, const shading::Scene& scene);

} // namespace nprt::app
