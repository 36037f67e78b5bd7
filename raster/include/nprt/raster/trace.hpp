#pragma once
// One pixel's history through the pipeline, for `nprt render --debug-pixel X,Y` (after pbrt's
// "debug with --debugstart"): when DrawState::trace is set, a draw rasterizes only that pixel
// (a 1x1 tile: the quad loop, helper lanes and derivatives are the same as in a full render) and
// records every primitive whose pixel bounds contain it, covered or not, with each stage's values.

#include "nprt/raster/framebuffer.hpp"

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace nprt::raster {

struct TracedFragment {
  std::uint32_t draw = 0;        ///< which traced draw call, from 0
  bool line = false;             ///< a line's parallelogram rather than a triangle
  std::uint32_t primitiveId = 0; ///< gl_PrimitiveID
  bool frontFacing = true;
  // Primitive assembly (the unclipped primitive's vertices).
  int vertexCount = 0;
  std::array<std::uint32_t, 3> vertex{};
  std::array<glm::vec4, 3> clip{};                ///< gl_Position
  std::array<glm::vec3, 3> window{};              ///< after the viewport transform (GL's origin, bottom left)
  std::array<std::int64_t, 3> fixedX{}, fixedY{}; ///< snapped to 1/256 pixel, half-pixel offset removed
  // Coverage.
  std::array<std::int64_t, 4> edge{}; ///< edge functions at the pixel centre (>= 0 inside; the 4th a line's)
  bool covered = false;
  // Interpolation, depth, shading (only when covered).
  std::array<float, 3> barycentric{}; ///< window-space l0, l1, l2
  std::array<float, 3> perspective{}; ///< perspective-correct weights (GL 4.6 eq. 14.9)
  std::vector<float> varyings;
  double z = 0;                        ///< window-space depth, polygon offset included
  std::uint32_t depth = 0, stored = 0; ///< its depth-buffer value, and the one it was tested against
  bool depthPass = true;
  glm::vec4 shaded{0.0F}; ///< gl_FragColor
  bool kept = false;      ///< not discarded and passed the depth test: written
  Rgba8 written{};        ///< the colour in the framebuffer after this fragment
};

struct PixelTrace {
  int x = 0, y = 0; ///< window coordinates, GL's origin (bottom left)
  std::uint32_t draws = 0;
  std::vector<TracedFragment> fragments;
};

} // namespace nprt::raster
