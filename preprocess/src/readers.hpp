#pragma once
// One function per file format; mesh_io.cpp chooses by extension.

#include "nprt/preprocess/mesh.hpp"

#include <string>
#include <string_view>

namespace nprt::preprocess::detail {

Mesh readOff(std::string_view bytes, const std::string& file);
Mesh readObj(std::string_view bytes, const std::string& file);
Mesh readPly(std::string_view bytes, const std::string& file);
Mesh readStl(std::string_view bytes, const std::string& file);

} // namespace nprt::preprocess::detail
