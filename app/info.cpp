// `nprt info`: what a mesh file holds, as text or as one JSON object.

#include "commands.hpp"

#include "nprt/preprocess/mesh_cache.hpp"
#include "nprt/preprocess/mesh_info.hpp"
#include "nprt/preprocess/mesh_io.hpp"

#include <nlohmann/json.hpp>

#include <iostream>

namespace nprt::app {

nlohmann::ordered_json meshInfoJson(const preprocess::Mesh& mesh, const std::string& name) {
  const preprocess::MeshInfo i = preprocess::meshInfo(mesh);
  nlohmann::ordered_json j;
  j["mesh"] = name.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(name);
  j["vertices"] = i.vertices;
  j["faces"] = i.faces;
  j["input_faces"] = i.inputFaces;
  j["degenerate_faces"] = i.degenerateFaces;
  j["duplicate_faces"] = i.duplicateFaces;
  j["edges"] = i.edges;
  j["boundary_edges"] = i.boundaryEdges;
  j["boundary_loops"] = i.boundaryLoops;
  j["non_manifold_edges"] = i.nonManifoldEdges;
  j["non_manifold_vertices"] = i.nonManifoldVertices;
  j["isolated_vertices"] = i.isolatedVertices;
  j["components"] = i.components;
  j["euler_characteristic"] = i.eulerCharacteristic;
  j["genus"] = i.genus ? nlohmann::ordered_json(*i.genus) : nlohmann::ordered_json(nullptr);
  j["bbox"] = {{"min", {i.bbox.min.x, i.bbox.min.y, i.bbox.min.z}},
               {"max", {i.bbox.max.x, i.bbox.max.y, i.bbox.max.z}}};
  return j;
}

int runInfo(const InfoOptions& o) {
  const auto path = preprocess::resolveMesh(o.mesh);
  const nlohmann::ordered_json j = meshInfoJson(preprocess::readMeshCached(path), path.string());
  if (o.json) {
    std::cout << j.dump() << '\n';
  } else {
    for (const auto& [k, v] : j.items())
      std::cout << k << ": " << (v.is_string() ? v.get<std::string>() : v.dump()) << '\n';
  }
  return 0;
}

} // namespace nprt::app
