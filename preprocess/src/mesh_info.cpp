#include "nprt/preprocess/mesh_info.hpp"

#include "nprt/preprocess/connectivity.hpp"

namespace nprt::preprocess {

MeshInfo meshInfo(const Mesh& mesh) {
  const Connectivity c(mesh.positions.size(), mesh.triangles);
  MeshInfo i;
  i.vertices = mesh.positions.size();
  i.faces = mesh.triangles.size();
  i.inputFaces = mesh.inputFaces;
  i.degenerateFaces = mesh.degenerateFaces;
  i.duplicateFaces = mesh.duplicateFaces;
  i.edges = c.edgeCount();
  i.boundaryEdges = c.boundaryEdgeCount();
  i.boundaryLoops = c.boundaryLoopCount();
  i.nonManifoldEdges = c.nonManifoldEdgeCount();
  i.nonManifoldVertices = c.nonManifoldVertexCount();
  i.components = c.componentCount();
  i.isolatedVertices = c.isolatedVertexCount();
  const auto used = static_cast<long long>(i.vertices - i.isolatedVertices);
  i.eulerCharacteristic = used - static_cast<long long>(i.edges) + static_cast<long long>(i.faces);
  if (i.boundaryEdges == 0 && i.nonManifoldEdges == 0 && i.nonManifoldVertices == 0 && i.eulerCharacteristic % 2 == 0)
    i.genus = static_cast<long long>(i.components) - i.eulerCharacteristic / 2;
  i.bbox = boundingBox(mesh.positions);
  return i;
}

} // namespace nprt::preprocess
