#pragma once
// A mesh file read through the on-disk cache (core/cache.hpp): the parsed arrays of a file's bytes,
// kept under a key of its extension and bytes, so that a second read skips the parser (the
// horse's OFF: 15-20 ms to parse, 3 ms from the cache). Every front end reads meshes so.

#include "nprt/preprocess/mesh.hpp"

#include <filesystem>

namespace nprt::preprocess {

/// readMesh(path), from the cache when it holds this file's bytes; the same arrays either way.
Mesh readMeshCached(const std::filesystem::path& path);

} // namespace nprt::preprocess
