#pragma once
// The counts `nprt info` prints, from a mesh and its connectivity.

#include "nprt/preprocess/mesh.hpp"

#include <optional>

namespace nprt::preprocess {

struct MeshInfo {
  std::size_t vertices = 0, faces = 0, inputFaces = 0, degenerateFaces = 0, duplicateFaces = 0;
  std::size_t edges = 0, boundaryEdges = 0, boundaryLoops = 0, nonManifoldEdges = 0, nonManifoldVertices = 0,
              components = 0, isolatedVertices = 0;
  /// Euler characteristic V - E + F over the vertices that triangles use.
  long long eulerCharacteristic = 0;
  /// Sum of the components' genera, only where the mesh is closed and manifold:
  /// chi = sum (2 - 2 g_i) gives g = components - chi / 2.
  std::optional<long long> genus;
  Box bbox;
};

MeshInfo meshInfo(const Mesh& mesh);

} // namespace nprt::preprocess
