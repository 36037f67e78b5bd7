#include "nprt/preprocess/mesh_cache.hpp"

#include "nprt/core/cache.hpp"
#include "nprt/preprocess/mesh_io.hpp"

#include <cctype>
#include <string>

namespace nprt::preprocess {

Mesh readMeshCached(const std::filesystem::path& path) {
  const std::string bytes = readMeshFile(path);
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  cache::KeyBuilder key("mesh");
  key.text(ext).bytes(bytes.data(), bytes.size());
  const cache::Key k = key.key();
  // The payload: the positions, the triangles and the reader's three counts.
  if (const auto cached = cache::load("mesh", k)) {
    Mesh m;
    cache::PayloadReader r(*cached);
    if (r.array(m.positions)
            .array(m.triangles)
            .value(m.inputFaces)
            .value(m.degenerateFaces)
            .value(m.duplicateFaces)
            .complete()) {
      m.source = path.string();
      return m;
    }
  }
  Mesh m = readMeshFromMemory(bytes, path.string(), path.extension().string());
  const std::string payload = cache::PayloadWriter()
                                  .array(m.positions)
                                  .array(m.triangles)
                                  .value(m.inputFaces)
                                  .value(m.degenerateFaces)
                                  .value(m.duplicateFaces)
                                  .bytes;
  cache::store("mesh", k, payload);
  return m;
}

} // namespace nprt::preprocess
