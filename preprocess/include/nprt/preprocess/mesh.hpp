#pragma once
// A triangle mesh as plain arrays: what every later stage (connectivity, normals, curvature, the
// renderers) consumes. Half-edge types stay inside preprocess (ARCHITECTURE.md).

#include <glm/vec3.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace nprt::preprocess {

using Index = std::uint32_t;
using Triangle = std::array<Index, 3>;

struct Mesh {
  std::vector<glm::vec3> positions; ///< #V vertex positions, in file order
  std::vector<Triangle> triangles;  ///< #F triangles (counter-clockwise = front), degenerate ones dropped

  // What the reader saw, for `nprt info`.
  std::size_t inputFaces = 0;      ///< polygons in the file, before triangulation
  std::size_t degenerateFaces = 0; ///< triangles dropped: a repeated index, or zero area
  std::size_t duplicateFaces = 0;  ///< triangles with the same vertex set as an earlier one (kept)
  std::string source;              ///< the file it came from, for messages
};

/// Axis-aligned bounding box of the positions (min, max); both zero for an empty mesh.
struct Box {
  glm::vec3 min{0.0F};
  glm::vec3 max{0.0F};
};
Box boundingBox(const std::vector<glm::vec3>& positions);

/// The similarity that maps the mesh into the unit sphere around its bounding-box centre:
/// p' = (p - centre) * scale, scale = 1 / max |p - centre|.
struct Normalisation {
  glm::vec3 centre{0.0F};
  float scale = 1.0F;
};
Normalisation unitSphereNormalisation(const std::vector<glm::vec3>& positions);
std::vector<glm::vec3> applyNormalisation(const std::vector<glm::vec3>& positions, const Normalisation& n);

} // namespace nprt::preprocess
