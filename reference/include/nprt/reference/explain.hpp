#pragma once
// Why two visibility images disagree at a pixel, decided geometrically in double precision:
// - Edge: the pixel centre lies within `edgeTolerancePx` of an edge of one of the two triangles
//   (float snapping, or a ray's float intersection test, may then fall either way);
// - DepthTie: both triangles cover the centre and their depths there differ by less than
//   `depthTolerance` (in window depth; the depth test may then fall either way);
// - Unexplained otherwise.

#include "nprt/raster/framebuffer.hpp"
#include <glm/vec3.hpp>

#include <cstdint>
#include <vector>

namespace nprt::reference {

enum class Mismatch { Edge, DepthTie, Unexplained };

struct MismatchCounts {
  std::size_t edge = 0, depthTie = 0, unexplained = 0;
};

/// `window`: the vertices in window space (x, y in pixels, z window depth), as the rasterizer sees
/// them (embree_visibility.hpp's windowSpaceVertices); `indices`: 3 per triangle.
Mismatch explainPixel(const std::vector<glm::vec3>& window, const std::vector<std::uint32_t>& indices, int x, int y,
                      std::uint32_t idA, std::uint32_t idB, double edgeTolerancePx, double depthTolerance);

/// Classifies every pixel where a and b differ in primitive id (coverage included).
MismatchCounts explainMismatches(const std::vector<glm::vec3>& window, const std::vector<std::uint32_t>& indices,
                                 const raster::Framebuffer& a, const raster::Framebuffer& b, double edgeTolerancePx,
                                 double depthTolerance);

} // namespace nprt::reference
