#pragma once
// A mesh file read through the on-disk cache (core/cache.hpp): the parsed arrays of a file's bytes,
// kept under a key of its extension and bytes, so that a second read skips the text parser (most of
// a small render's reading). Every front end reads meshes so; the benches parse, to time it.

#include "nprt/preprocess/mesh.hpp"

#include <filesystem>

namespace nprt::preprocess {

/// readMesh(path), from the cache when it holds this file's bytes; the same arrays either way.
Mesh readMeshCached(const std::filesystem::path& path);

} // namespace nprt::preprocess
