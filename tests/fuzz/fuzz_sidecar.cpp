// libFuzzer harness: a mesh's sidecar NAME.nprt (preprocess/mesh_io.hpp). A finding is an
// exception other than nprt::FileError, a sanitizer report, or an accepted up axis other than
// x, y, z or unsaid.

#include "nprt/core/error.hpp"
#include "nprt/preprocess/mesh_io.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const nprt::preprocess::MeshSidecar s =
        nprt::preprocess::parseSidecar(std::string(reinterpret_cast<const char*>(data), size), "mesh.nprt");
    if (!(s.up.empty() || s.up == "x" || s.up == "y" || s.up == "z")) {
      std::fprintf(stderr, "fuzz_sidecar: up axis '%s' accepted\n", s.up.c_str());
      std::abort();
    }
  } catch (const nprt::FileError&) {
  }
  return 0;
}
