// libFuzzer harness: a mesh's sidecar NAME.nprt (preprocess/mesh_io.hpp). A finding is an
// exception other than nprt::FileError, a sanitizer report, an accepted up axis other than
// x, y, z, -x, -y, -z or unsaid, or an accepted rotation not finite or beyond +-1e6 degrees.

#include "nprt/core/error.hpp"
#include "nprt/preprocess/mesh_io.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const nprt::preprocess::MeshSidecar s =
        nprt::preprocess::parseSidecar(std::string(reinterpret_cast<const char*>(data), size), "mesh.nprt");
    static const std::set<std::string> axes{"", "x", "y", "z", "-x", "-y", "-z"};
    if (!axes.count(s.up)) {
      std::fprintf(stderr, "fuzz_sidecar: up axis '%s' accepted\n", s.up.c_str());
      std::abort();
    }
    if (s.rotate)
      for (float r : *s.rotate)
        if (!(std::abs(r) <= 1e6F)) {
          std::fprintf(stderr, "fuzz_sidecar: rotation %g accepted\n", static_cast<double>(r));
          std::abort();
        }
  } catch (const nprt::FileError&) {
  }
  return 0;
}
