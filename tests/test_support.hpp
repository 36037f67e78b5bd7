#pragma once
// Helpers shared by the tests: where the shared meshes are.

#include <filesystem>
#include <string>
#include <vector>

namespace nprt::test {

inline std::filesystem::path sharedMeshes() {
  return std::filesystem::path(NPRT_SOURCE_DIR) / ".." / "shared" / "meshes";
}

inline std::vector<std::string> sharedMeshNames() {
  return {"horse", "camel",     "bunny",     "fandisk", "elephant-with-holes", "mesh_with_border",
          "eight", "cube_quad", "torus_quad"};
}

} // namespace nprt::test
