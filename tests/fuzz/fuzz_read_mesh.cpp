// libFuzzer harness for one mesh reader (NPRT_FUZZ_FORMAT: off, obj, ply or stl; tests/fuzz/README.md).
// The bytes go to the reader exactly as `nprt` would give them from a file. A malformed file must
// end as an nprt::FileError; anything else (another exception, a crash, a sanitizer report, a
// hang or an allocation past -malloc_limit_mb) is a finding. A file that is accepted must hold
// what mesh_io.hpp promises: finite normal (or zero) coordinates, indices in range, at least one
// triangle and no triangle with a repeated index.

#include "nprt/core/error.hpp"
#include "nprt/preprocess/mesh_io.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#ifndef NPRT_FUZZ_FORMAT
#error "NPRT_FUZZ_FORMAT must name the format (off, obj, ply, stl)"
#endif

namespace {
[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "fuzz_read_%s: accepted file breaks an invariant: %s\n", NPRT_FUZZ_FORMAT, what);
  std::abort();
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  nprt::preprocess::Mesh mesh;
  try {
    mesh = nprt::preprocess::readMeshFromMemory(bytes, "fuzz." NPRT_FUZZ_FORMAT, NPRT_FUZZ_FORMAT);
  } catch (const nprt::FileError&) {
    return 0; // refused with file:line, as it should be
  }
  if (mesh.triangles.empty()) finding("no triangles");
  for (const auto& p : mesh.positions)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(p[k]) || (p[k] != 0.0F && !std::isnormal(p[k])))
        finding("a non-finite or subnormal coordinate");
  for (const auto& t : mesh.triangles) {
    for (auto i : t)
      if (i >= mesh.positions.size()) finding("an index out of range");
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) finding("a triangle with a repeated index");
  }
  return 0;
}
