#pragma once
// What a render will need, estimated from the mesh's counts and the options before anything big is
// allocated (the reliability issue: refuse with the estimate rather than be killed mid-render).
// Each part is the size of the arrays the code allocates (sizeof x count), not a fitted constant,
// except the curvature estimator's working set, which is measured (memory.cpp says where).

#include "nprt/shading/scene.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace nprt::shading {

struct MemoryEstimate {
  struct Part {
    std::string what;
    std::uint64_t bytes = 0;
  };
  std::vector<Part> parts;
  std::uint64_t total() const;
  /// "1.9 GiB: scene 1.0 GiB, draw 0.2 GiB, ..." (the largest parts first).
  std::string describe() const;
};

/// The peak of makeScene + renderCpu for a mesh of `vertices` and `triangles` (holding
/// `meshBytes`) with `options`: the larger of the two phases, by part. With `embreeLines`, Embree's
/// BVH; `framebuffers`: colour+depth+id buffers held at once (compare: 2).
MemoryEstimate estimateRenderMemory(std::size_t vertices, std::size_t triangles, const SceneOptions& options,
                                    std::uint64_t meshBytes, bool embreeLines = false, int framebuffers = 1);

/// The memory this machine gives us: physical memory, or the cgroup's limit where lower (a
/// container, a batch job's slot). 0 when unknown.
std::uint64_t availableMemory();

/// "512M", "2G", "1.5GiB", "1000000" -> bytes (K, M, G, T are powers of 1024); throws nprt::Error.
std::uint64_t parseBytes(const std::string& text);
/// Bytes as "1.23 GiB" / "456 MiB" / "789 KiB".
std::string formatBytes(std::uint64_t bytes);

} // namespace nprt::shading
