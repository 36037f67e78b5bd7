#pragma once
// Why two visibility images disagree at a pixel, decided geometrically in double precision:
// - Edge: the pixel centre lies within `edgeTolerancePx` of an edge of one of the two triangles
//   (float snapping, or a ray's float intersection test, may then fall either way);
// - DepthTie: both triangles cover the centre and their depths there differ by less than
//   `depthTolerance` (in window depth; the depth test may then fall either way);
// - Line: a feature line covers the pixel (in a render of the lines alone): a wide line's
//   parallelogram (GL 4.6 §14.5) against the mesh pushed back by polygon offset decides it, not a
//   triangle's edge or depth. Or the other image shows there a line that the lines alone draw
//   within the line's width of it (the same primitive id and colour): a line whose centre passes
//   within a snap step of a pixel centre has both of its long sides within a thousandth of a pixel
//   of a pixel centre, one line width apart, and one 1/256-pixel step of a vertex moves the whole
//   side pair across them (one image draws the pixel above, the other the one below);
// - Unexplained otherwise.

#include "nprt/raster/framebuffer.hpp"
#include <glm/vec3.hpp>

#include <cstdint>
#include <vector>

namespace nprt::reference {

enum class Mismatch { Edge, DepthTie, Line, Unexplained };
/// "edge", "depth-tie", "line", "unexplained": report.json's names.
const char* mismatchName(Mismatch m);

struct MismatchCounts {
  std::size_t edge = 0, depthTie = 0, line = 0, unexplained = 0;
  std::size_t total() const { return edge + depthTie + line + unexplained; }
};

/// One pixel where the two primitive ids differ (coverage included), in GL's window coordinates.
struct PixelMismatch {
  int x, y;
  std::uint32_t idA, idB;
  Mismatch why;
};

/// `window`: the vertices in window space (x, y in pixels, z window depth), as the rasterizer sees
/// them (embree_visibility.hpp's windowSpaceVertices); `indices`: 3 per triangle.
Mismatch explainPixel(const std::vector<glm::vec3>& window, const std::vector<std::uint32_t>& indices, int x, int y,
                      std::uint32_t idA, std::uint32_t idB, double edgeTolerancePx, double depthTolerance);

/// Every pixel where a and b differ in primitive id (coverage included), classified, bottom row first.
/// `lines` (optional): the scene's lines rendered alone (any primitive id there is a line pixel),
/// `lineWidthPx` wide (how far from b's line pixel its line may lie there).
std::vector<PixelMismatch> classifyMismatches(const std::vector<glm::vec3>& window,
                                              const std::vector<std::uint32_t>& indices, const raster::Framebuffer& a,
                                              const raster::Framebuffer& b, double edgeTolerancePx,
                                              double depthTolerance, const raster::Framebuffer* lines = nullptr,
                                              int lineWidthPx = 0);

/// Their counts by class.
MismatchCounts explainMismatches(const std::vector<glm::vec3>& window, const std::vector<std::uint32_t>& indices,
                                 const raster::Framebuffer& a, const raster::Framebuffer& b, double edgeTolerancePx,
                                 double depthTolerance);

} // namespace nprt::reference
