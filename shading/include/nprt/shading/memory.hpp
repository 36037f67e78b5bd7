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

/// The memory this machine gives us: physical memory, or the limit of this process's cgroup or
/// of one of its ancestors where lower (v2 or v1: a container, a batch job's slot). 0 when unknown.
std::uint64_t availableMemory();

/// This process's resident memory now (/proc/self/statm), 0 when unknown.
std::uint64_t residentBytes();
/// The resident memory `main` measured before any work (the program and its libraries: about
/// 132 MiB for nprt, most of it OpenImageIO's dependencies); 0 until set.
std::uint64_t& startupFootprint();
/// What a render holds beyond the start-up footprint and its arrays: the pages of the libraries
/// touched after main's start, worker thread stacks, the allocator's arenas and slack, the hatch
/// textures' mip chains. Measured: one-pixel renders of a tetrahedron in each style peak 15-18 MiB
/// above the resident size at main's start, and the allocator keeps up to 16 MiB more on large
/// renders (peak RSS against the arrays' sum on the horse, camel and bunny).
inline constexpr std::uint64_t kRuntimeBytes = std::uint64_t{40} << 20;
/// Adds the two parts above to an estimate, so that it bounds the process's whole peak RSS.
void addFootprint(MemoryEstimate& e);

/// "512M", "2G", "1.5GiB", "1000000" -> bytes (K, M, G, T are powers of 1024); throws nprt::Error.
std::uint64_t parseBytes(const std::string& text);
/// Bytes as "1.23 GiB" / "456 MiB" / "789 KiB".
std::string formatBytes(std::uint64_t bytes);

} // namespace nprt::shading
