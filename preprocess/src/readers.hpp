#pragma once
// The mesh readers, one function per file format in its own file (read_<format>.cpp), and the
// table that mesh_io.cpp reads: a new format is its file, its line here and its source in
// preprocess/CMakeLists.txt (and a fuzzer, tests/fuzz/CMakeLists.txt).

#include "nprt/preprocess/mesh.hpp"

#include <string>
#include <string_view>

namespace nprt::preprocess::detail {

Mesh readOff(std::string_view bytes, const std::string& file);
Mesh readObj(std::string_view bytes, const std::string& file);
Mesh readPly(std::string_view bytes, const std::string& file);
Mesh readStl(std::string_view bytes, const std::string& file);

struct MeshReader {
  std::string_view extension; ///< lower case, without the dot
  Mesh (*read)(std::string_view bytes, const std::string& file);
};

/// Every format, in the order a name is looked up in NPRT_MODEL_PATH (resolveMesh).
inline constexpr MeshReader kMeshReaders[] = {
    {"off", readOff},
    {"obj", readObj},
    {"ply", readPly},
    {"stl", readStl},
};

} // namespace nprt::preprocess::detail
