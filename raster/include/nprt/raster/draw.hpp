#pragma once
// glDrawElements(GL_TRIANGLES / GL_LINES) on the CPU: the pipeline, stage by stage.
//   1. vertex stage     every vertex once, in parallel (a pure function of the vertex id), then its
//                       perspective division, viewport transform and snapping (setup.hpp), once
//   2. primitive stage  chunks of primitives in parallel: clip (clip.hpp), set up (setup.hpp), and
//                       bin into the 64x64 tiles each one's bounds touch, per chunk
//   3. rasterization    tiles in parallel; within a tile, primitives in submission order (chunk by
//                       chunk, in order within each): through a visibility buffer where the shader
//                       allows it (visibility.hpp), else fragment by fragment (rasterize.hpp)
// Every pixel is written by one tile, and within it in submission order, so the image is
// bit-identical for every thread count and every run (ARCHITECTURE.md, "Threads and determinism").
// A clear given in DrawState is done by each tile just before it rasterizes (llvmpipe bins the
// clear as a tile command too, lp_rast_clear_color): the tile's memory is written once, hot.

#include "nprt/core/parallel.hpp"
#include "nprt/raster/clip.hpp"
#include "nprt/raster/framebuffer.hpp"
#include "nprt/raster/isa.hpp"
#include "nprt/raster/rasterize.hpp"
#include "nprt/raster/setup.hpp"
#include "nprt/raster/shader.hpp"
#include "nprt/raster/state.hpp"
#include "nprt/raster/stats.hpp"
#include "nprt/raster/visibility.hpp"

#include <emmintrin.h>

#include <bit>
#include <chrono>
#include <span>
#include <vector>

namespace nprt::raster {
inline namespace NPRT_ISA {

/// The buffers of a draw call, kept between calls (per thread and varying count) so that a frame
/// allocates nothing once warm: fresh pages cost more than the rasterization itself (measured on
/// this machine: 30% of a frame in the kernel's page-fault path before this).
template <int N> struct DrawBuffers {
  std::vector<ClipVertex<N>> verts;
  std::vector<ProjectedVertex> projected;
  std::vector<std::uint32_t> outcodes;
  struct Chunk {
    std::vector<SetupTriangle<N>> setups;
    std::vector<std::vector<std::uint32_t>> bins; ///< per tile: indices into setups, in order
  };
  std::vector<Chunk> chunks;

  static DrawBuffers& forThisThread() {
    thread_local DrawBuffers buffers;
    return buffers;
  }
};

/// Per-thread list of one tile's primitives, gathered from the chunks' bins.
template <int N> std::vector<const SetupTriangle<N>*>& tilePrimitives() {
  thread_local std::vector<const SetupTriangle<N>*> list;
  return list;
}

enum class Topology { Triangles, Lines };

namespace detail {

/// Clears the tile's pixels to the DrawState's clear values.
/// Fills n 32-bit words. `streaming`: with non-temporal stores, which skip reading the lines
/// into the cache first: for a tile nothing will be drawn into, whose memory is written once.
inline void fill32(std::uint32_t* p, std::size_t n, std::uint32_t v, bool streaming) {
  if (!streaming) {
    std::fill_n(p, n, v);
    return;
  }
  std::size_t i = 0;
  for (; i < n && (reinterpret_cast<std::uintptr_t>(p + i) & 15); ++i) p[i] = v;
  const __m128i v4 = _mm_set1_epi32(static_cast<int>(v));
  for (; i + 4 <= n; i += 4) _mm_stream_si128(reinterpret_cast<__m128i*>(p + i), v4);
  for (; i < n; ++i) p[i] = v;
}

/// Clears the tile's pixels to the DrawState's clear values.
inline void clearTile(Framebuffer& fb, const Tile& tile, const ClearValues& c, bool streaming) {
  const std::uint32_t depth =
      fb.depthFormat() == DepthFormat::D24 ? depthToD24(c.depth) : std::bit_cast<std::uint32_t>(c.depth);
  const bool prim = fb.hasPrimitiveIds();
  static_assert(sizeof(Rgba8) == 4);
  const std::uint32_t colour = std::bit_cast<std::uint32_t>(c.colour);
  for (int y = tile.y0; y < tile.y1; ++y) {
    const std::size_t row = fb.index(tile.x0, y), n = static_cast<std::size_t>(tile.x1 - tile.x0);
    fill32(reinterpret_cast<std::uint32_t*>(fb.colours().data() + row), n, colour, streaming);
    fill32(fb.depthStorage().data() + row, n, depth, streaming);
    if (prim) fill32(fb.primitiveIdStorage().data() + row, n, kNoPrimitive, streaming);
  }
}

/// The pixel trace (trace.hpp): only its pixel, every primitive in submission order.
template <class Shader> void tracePixel(Framebuffer& fb, const DrawState& state, const Shader& shader,
                                        Topology topology, std::span<const std::uint32_t> indices,
                                        const DrawBuffers<Shader::kVaryings>& buf, std::size_t chunkCount,
                                        const Viewport& vp) {
  PixelTrace& tr = *state.trace;
  const std::size_t perPrim = topology == Topology::Triangles ? 3 : 2;
  const std::size_t first = tr.fragments.size();
  const Tile pixel{tr.x, tr.y, tr.x + 1, tr.y + 1};
  if (tr.x >= 0 && tr.y >= 0 && tr.x < vp.width && tr.y < vp.height)
    for (std::size_t ch = 0; ch < chunkCount; ++ch)
      for (const auto& s : buf.chunks[ch].setups)
        if (s.minX <= tr.x && tr.x <= s.maxX && s.minY <= tr.y && tr.y <= s.maxY)
          rasterizeTriangle<Shader, true>(s, pixel, state, shader, fb, &tr);
  for (std::size_t k = first; k < tr.fragments.size(); ++k) { // the primitive's own vertices
    TracedFragment& f = tr.fragments[k];
    f.line = topology == Topology::Lines;
    f.vertexCount = static_cast<int>(perPrim);
    const std::uint32_t* idx = &indices[perPrim * (f.primitiveId - state.primitiveIdBase)];
    for (std::size_t v = 0; v < perPrim; ++v) {
      f.vertex[v] = idx[v];
      f.clip[v] = buf.verts[idx[v]].position;
      const WindowVertex w = toWindow(f.clip[v], vp);
      f.window[v] = {w.x, w.y, w.z};
      f.fixedX[v] = snap(w.x), f.fixedY[v] = snap(w.y);
    }
  }
  ++tr.draws;
}

} // namespace detail

/// glDrawElements(GL_TRIANGLES or GL_LINES, indices) with `shader` over vertices 0..vertexCount-1.
/// An index out of range drops its primitive (GL leaves the result undefined).
template <class Shader> void draw(Framebuffer& fb, const DrawState& state, const Shader& shader, Topology topology,
                                  std::uint32_t vertexCount, std::span<const std::uint32_t> indices) {
  constexpr int N = Shader::kVaryings;
  using Vertex = ClipVertex<N>;
  using Clock = std::chrono::steady_clock;
  const Viewport vp{0, 0, fb.width(), fb.height()};
  const ClipPlanes planes = ClipPlanes::forViewport(vp.width, vp.height);
  const bool d32f = fb.depthFormat() == DepthFormat::D32F;
  const std::size_t perPrim = topology == Topology::Triangles ? 3 : 2;
  DrawStats* stats = state.stats;
  auto lap = [stats, t = Clock::now()](double DrawStats::*field) mutable {
    if (!stats) return;
    const auto now = Clock::now();
    stats->*field += std::chrono::duration<double, std::milli>(now - t).count();
    t = now;
  };

  DrawBuffers<N>& buf = DrawBuffers<N>::forThisThread();
  auto& verts = buf.verts;
  auto& projected = buf.projected;
  auto& outcodes = buf.outcodes;
  verts.resize(vertexCount);
  projected.resize(vertexCount);
  outcodes.resize(vertexCount);

  // 1. Vertex stage; vertices inside every clip plane are projected here, once.
  parallel::forRange<std::uint32_t>(0, vertexCount, 1024, [&](const auto& r) {
    for (std::uint32_t i = r.begin(); i != r.end(); ++i) {
      shader.vertex(i, verts[i].position, verts[i].varying.data());
      outcodes[i] = planes.outcode(verts[i].position);
      if (!outcodes[i]) projected[i] = project(verts[i].position, vp);
    }
  });
  lap(&DrawStats::vertexMs);

  // 2. Primitive stage and binning, in chunks whose outputs keep submission order.
  const int tilesX = (vp.width + kTileSize - 1) / kTileSize, tilesY = (vp.height + kTileSize - 1) / kTileSize;
  const std::size_t tileCount = static_cast<std::size_t>(tilesX) * tilesY;
  const std::size_t primCount = indices.size() / perPrim;
  constexpr std::size_t kChunk = 4096;
  const std::size_t chunkCount = (primCount + kChunk - 1) / kChunk;
  if (buf.chunks.size() < chunkCount) buf.chunks.resize(chunkCount);
  const bool binning = !state.trace;
  parallel::forEach(std::size_t{0}, chunkCount, [&](std::size_t ch) {
    auto& out = buf.chunks[ch].setups;
    auto& bins = buf.chunks[ch].bins;
    out.clear();
    if (bins.size() < tileCount) bins.resize(tileCount);
    for (std::size_t b = 0; b < tileCount; ++b) bins[b].clear();
    const std::size_t end = std::min(primCount, (ch + 1) * kChunk);
    // Set up in place at the end of `out`; kept (and binned) when setup accepts it.
    auto next = [&]() -> SetupTriangle<N>& { return out.emplace_back(); };
    auto emit = [&](bool accepted) {
      if (!accepted) {
        out.pop_back();
        return;
      }
      const SetupTriangle<N>& s = out.back();
      if (binning)
        for (int ty = s.minY / kTileSize; ty <= s.maxY / kTileSize; ++ty)
          for (int tx = s.minX / kTileSize; tx <= s.maxX / kTileSize; ++tx)
            bins[static_cast<std::size_t>(ty) * tilesX + tx].push_back(static_cast<std::uint32_t>(out.size() - 1));
    };
    for (std::size_t t = ch * kChunk; t < end; ++t) {
      const std::uint32_t* idx = &indices[perPrim * t];
      if (t + 8 < end) // vertices are fetched in index order, which need not follow memory order
        for (std::size_t k = 0; k < perPrim; ++k)
          if (const std::uint32_t i = idx[8 * perPrim + k]; i < vertexCount) {
            __builtin_prefetch(&verts[i]);
            __builtin_prefetch(&projected[i]);
          }
      bool valid = true;
      std::uint32_t all = ~0u, any = 0;
      for (std::size_t k = 0; k < perPrim; ++k) {
        valid = valid && idx[k] < vertexCount;
        if (!valid) break;
        all &= outcodes[idx[k]];
        any |= outcodes[idx[k]];
      }
      if (!valid || all) continue; // out of range, or all vertices outside one plane
      const auto primId = static_cast<std::uint32_t>(t) + state.primitiveIdBase;
      if (topology == Topology::Lines) {
        Vertex a = verts[idx[0]], b = verts[idx[1]];
        if (any && !clipLine(a, b, any, planes)) continue;
        emit(setupLine(a, b, vp, state, d32f, primId, next()));
      } else if (!any) {
        emit(setupTriangle(projected[idx[0]], projected[idx[1]], projected[idx[2]], verts[idx[0]], verts[idx[1]],
                           verts[idx[2]], vp, state, d32f, primId, next()));
      } else {
        const ClipPolygon<N> poly = clipTriangle(verts[idx[0]], verts[idx[1]], verts[idx[2]], any, planes);
        for (int k = 1; k + 1 < poly.count; ++k)
          emit(setupTriangle(poly.v[0], poly.v[k], poly.v[k + 1], vp, state, d32f, primId, next()));
      }
    }
  });
  lap(&DrawStats::setupMs);

  if (state.trace) {
    if (state.clear) fb.clear(state.clear->colour, state.clear->depth);
    detail::tracePixel(fb, state, shader, topology, indices, buf, chunkCount, vp);
    return;
  }
  if (stats) {
    ++stats->draws;
    stats->vertices += vertexCount;
    stats->primitives += primCount;
    for (std::size_t ch = 0; ch < chunkCount; ++ch) {
      stats->setUp += buf.chunks[ch].setups.size();
      for (std::size_t b = 0; b < tileCount; ++b) stats->binned += buf.chunks[ch].bins[b].size();
    }
  }

  // 3. Rasterization, one tile per task.
  const bool visibleOnly = shadesVisibleOnly<Shader>() && !state.blend && topology == Topology::Triangles;
  parallel::forEach(std::size_t{0}, tileCount, [&](std::size_t b) {
    const int tx = static_cast<int>(b % tilesX), ty = static_cast<int>(b / tilesX);
    const Tile tile{tx * kTileSize, ty * kTileSize, std::min((tx + 1) * kTileSize, vp.width),
                    std::min((ty + 1) * kTileSize, vp.height)};
    auto& prims = tilePrimitives<N>();
    prims.clear();
    for (std::size_t ch = 0; ch < chunkCount; ++ch) {
      const auto& chunk = buf.chunks[ch];
      for (std::uint32_t i : chunk.bins[b]) prims.push_back(&chunk.setups[i]);
    }
    if (state.clear) {
      const auto c0 = stats ? nowNs() : 0;
      detail::clearTile(fb, tile, *state.clear, prims.empty());
      if (stats) stats->clearNs += nowNs() - c0;
    }
    if constexpr (shadesVisibleOnly<Shader>()) {
      if (visibleOnly) {
        TileCounts counts;
        counts.timed = stats != nullptr;
        rasterizeTileVisible<Shader>(prims, tile, state, shader, fb, counts);
        if (stats) {
          stats->fragments += counts.fragments;
          stats->depthPassed += counts.depthPassed;
          stats->shaded += counts.shaded;
          stats->coverageNs += counts.coverageNs;
          stats->shadingNs += counts.shadingNs;
        }
        return;
      }
    }
    const auto r0 = stats ? nowNs() : 0;
    for (const SetupTriangle<N>* s : prims) rasterizeTriangle(*s, tile, state, shader, fb);
    if (stats) stats->coverageNs += nowNs() - r0;
  });
  _mm_sfence(); // the streaming stores are visible before anyone reads the framebuffer
  lap(&DrawStats::rasterMs);
}

template <class Shader> void drawTriangles(Framebuffer& fb, const DrawState& state, const Shader& shader,
                                           std::uint32_t vertexCount, std::span<const std::uint32_t> indices) {
  draw(fb, state, shader, Topology::Triangles, vertexCount, indices);
}

template <class Shader> void drawLines(Framebuffer& fb, const DrawState& state, const Shader& shader,
                                       std::uint32_t vertexCount, std::span<const std::uint32_t> indices) {
  draw(fb, state, shader, Topology::Lines, vertexCount, indices);
}

} // namespace NPRT_ISA
} // namespace nprt::raster
