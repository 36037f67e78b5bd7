#pragma once
// The curvature style's legend: its colour bar with the values at the ends and the middle, drawn
// into the image's right margin by `nprt render` (the images compared by `nprt compare` have none).

#include "nprt/raster/framebuffer.hpp"
#include "nprt/shading/scene.hpp"

namespace nprt::app {

/// Draws the legend of a curvature scene into fb (the scene's image, bottom row first).
void drawCurvatureLegend(raster::Framebuffer& fb, const shading::Scene& scene);

} // namespace nprt::app
