#pragma once
// Counters and stage times of draw calls, for the benchmark (bench/bench_raster.cpp) and for
// anyone asking where a frame's time goes. Filled only when DrawState::stats is set; the counters
// are exact (they do not depend on the thread count), the times are wall-clock per stage.

#include <atomic>
#include <cstdint>

namespace nprt::raster {

struct DrawStats {
  // Wall-clock milliseconds per stage (draw.hpp), summed over draws: the vertex stage (with
  // projection), the primitive stage (clipping, setup and binning), rasterization (a clear given
  // in DrawState included: each tile clears itself first).
  double vertexMs = 0, setupMs = 0, rasterMs = 0;
  // The rasterization stage split, in thread time summed over tiles (at one thread, a split of
  // rasterMs): the clear, coverage with the depth test (the visibility pass), the deferred
  // primitives' planes, and the fragment stage with the colour writes (visibility.hpp); the
  // per-fragment path counts as coverage.
  std::atomic<std::uint64_t> clearNs{0}, coverageNs{0}, planesNs{0}, shadingNs{0};
  std::uint64_t draws = 0;
  std::uint64_t vertices = 0;   ///< vertices shaded
  std::uint64_t primitives = 0; ///< primitives submitted
  std::uint64_t setUp = 0;      ///< triangles (or line parallelograms) after clipping, culling and setup
  std::uint64_t binned = 0;     ///< (primitive, tile) pairs
  // Fragment work, counted on the visibility-buffer path (visibility.hpp) only.
  std::atomic<std::uint64_t> fragments{0};   ///< fragments produced by rasterization (covered pixels)
  std::atomic<std::uint64_t> depthPassed{0}; ///< of them, those that passed the depth test
  std::atomic<std::uint64_t> shaded{0};      ///< fragment-stage invocations (one per visible pixel)
};

} // namespace nprt::raster
