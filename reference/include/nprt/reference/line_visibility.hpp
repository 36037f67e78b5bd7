#pragma once
// Line visibility by ray casting (the second of the two ways; the first is the depth buffer with
// polygon offset). Each segment is cut into pieces of at most half a pixel on screen; a piece is
// visible when the segment from its midpoint towards the eye meets no triangle. The ray starts
// `tolerance` (model units; the model fills the unit sphere) along the way, so that the two
// faces the edge lies on do not hide it. Visible pieces are joined and replace the scene's lines,
// which are then drawn without a depth test.

#include "nprt/shading/scene.hpp"

namespace nprt::reference {

struct LineVisibilityStats {
  std::size_t segments = 0, pieces = 0, visiblePieces = 0;
};

inline constexpr float kLineTolerance =
    2e-3F; // about 1 pixel at 1000 pixels across the model ///< about 1 pixel at 1000 pixels across the model

LineVisibilityStats applyEmbreeLineVisibility(shading::Scene& scene, float tolerance = kLineTolerance);

} // namespace nprt::reference
