#pragma once
// Shared back end of the readers: collects vertices and polygons, checks indices, triangulates as a
// fan, drops degenerate triangles and counts duplicates (mesh_io.hpp states the rules).

#include "nprt/core/error.hpp"
#include "nprt/preprocess/mesh.hpp"

#include <cstdint>
#include <span>
#include <string>

namespace nprt::preprocess::detail {

/// Why a vertex is refused (nullptr: it is not): NaN, infinite or subnormal coordinates.
const char* badCoordinates(const glm::vec3& p);

class MeshBuilder {
public:
  explicit MeshBuilder(std::string file) { mesh_.source = std::move(file); }

  /// Appends a vertex; `line` is where it was read (0 for binary input).
  void vertex(double x, double y, double z, std::size_t line);
  /// Appends a polygon of already-resolved 0-based indices; `line` for messages.
  void polygon(std::span<const std::int64_t> indices, std::size_t line);
  std::size_t vertexCount() const { return mesh_.positions.size(); }
  /// Finishes: throws when there is no face, or only degenerate ones.
  Mesh finish();

private:
  Mesh mesh_;
};

} // namespace nprt::preprocess::detail
