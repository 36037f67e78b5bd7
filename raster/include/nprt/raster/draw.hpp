#pragma once
// glDrawElements(GL_TRIANGLES / GL_LINES) on the CPU: the pipeline, stage by stage.
//   1. vertex stage     every vertex once, in parallel (a pure function of the vertex id), then its
//                       perspective division, viewport transform and snapping (setup.hpp), once;
//                       for per-corner vertices with shared positions, every position once
//   2. primitive stage  chunks of primitives in parallel: clip (clip.hpp), set up (setup.hpp, setup_line.hpp), and
//                       bin into the 64x64 tiles each one's bounds touch, per chunk; for the
//                       visibility buffer an unclipped triangle's varying planes are deferred
//   3. rasterization    tiles in parallel; within a tile, primitives in submission order (chunk by
//                       chunk, in order within each): through a visibility buffer where the shader
//                       allows it (visibility.hpp: the deferred planes made where a triangle owns
//                       a pixel), else fragment by fragment (rasterize.hpp)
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
#include "nprt/raster/setup_line.hpp"
#include "nprt/raster/shader.hpp"
#include "nprt/raster/state.hpp"
#include "nprt/raster/stats.hpp"
#include "nprt/raster/vertex.hpp"
#include "nprt/raster/visibility.hpp"

#include <emmintrin.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstring>
#include <span>
#include <vector>

namespace nprt::raster {
inline namespace NPRT_ISA {

/// The buffers of a draw call, kept between calls (per thread and varying count) so that a frame
/// allocates nothing once warm: fresh pages cost more than the rasterization itself (measured on
/// this machine: 30% of a frame in the kernel's page-fault path before this).
template <int N> struct DrawBuffers {
  std::vector<ClipVertex<N>> verts; ///< per vertex, or with shared positions per position
  std::vector<ProjectedVertex> projected;
  std::vector<std::uint32_t> outcodes;
  struct Chunk {
    std::vector<SetupTriangle<N>> setups;
    /// The planes of the records made with theirs (not deferred: setup.hpp), and those records'
    /// indices, both in order: the records point to their planes once the chunk is set up.
    std::vector<VaryingPlanes<N>> planes;
    std::vector<std::uint32_t> withPlanes;
    std::vector<std::vector<std::uint32_t>> bins; ///< per tile: indices into setups, in order
  };
  std::vector<Chunk> chunks;

  static DrawBuffers& forThisThread() {
    thread_local DrawBuffers buffers;
    return buffers;
  }
};

/// A chunk's own vertices in a drawArrays call, shaded by the task that sets the chunk up.
template <int N> struct ChunkVertices {
  std::vector<ClipVertex<N>> verts;
  std::vector<ProjectedVertex> projected;
  std::vector<std::uint32_t> outcodes;

  static ChunkVertices& forThisThread() {
    thread_local ChunkVertices v;
    return v;
  }
};

/// Per-thread list of one tile's primitives, gathered from the chunks' bins.
template <int N> std::vector<const SetupTriangle<N>*>& tilePrimitives() {
  thread_local std::vector<const SetupTriangle<N>*> list;
  return list;
}

enum class Topology { Triangles, Lines };

/// Primitives per chunk of the primitive stage (a task); DrawState::batchChunks chunks make a batch.
inline constexpr std::size_t kChunkPrimitives = 4096;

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

/// A clear's colour and depth as the buffers store them.
struct ClearBits {
  std::uint32_t colour, depth;
};
inline ClearBits clearBits(const Framebuffer& fb, const ClearValues& c) {
  static_assert(sizeof(Rgba8) == 4);
  return {std::bit_cast<std::uint32_t>(c.colour),
          fb.depthFormat() == DepthFormat::D24 ? depthToD24(c.depth) : std::bit_cast<std::uint32_t>(c.depth)};
}

/// Clears the tile's pixels to the DrawState's clear values.
inline void clearTile(Framebuffer& fb, const Tile& tile, const ClearValues& c, bool streaming) {
  const ClearBits bits = clearBits(fb, c);
  const Framebuffer::Pixels px = fb.pixels();
  for (int y = tile.y0; y < tile.y1; ++y) {
    const std::size_t row = fb.index(tile.x0, y), n = static_cast<std::size_t>(tile.x1 - tile.x0);
    fill32(reinterpret_cast<std::uint32_t*>(px.colour + row), n, bits.colour, streaming);
    fill32(px.depth + row, n, bits.depth, streaming);
    if (px.primitiveId) fill32(px.primitiveId + row, n, kNoPrimitive, streaming);
  }
  // Streaming stores are weakly ordered: one fence on this thread, before the tile is handed on.
  // Once a tile, not once a row: each fence waits for the stores in flight to reach memory (a
  // fence per row made the clear of a 1080p frame 11 ms instead of 1.1, at one thread).
  if (streaming) _mm_sfence();
}

/// What the stages of one draw call share: its arguments and what follows from them.
template <class Shader> struct DrawCall {
  static constexpr int N = Shader::kVaryings;
  static constexpr bool kSplit = splitsVertexStage<Shader>();
#if defined(NPRT_BUILD_AVX2)
  static constexpr bool kWideSetup = true; ///< deferred triangles set up four at a time (setup.hpp)
#else
  static constexpr bool kWideSetup = false;
#endif
  using Vertex = ClipVertex<N>;
  Framebuffer& fb;
  const DrawState& state;
  const Shader& shader;
  Topology topology;
  std::uint32_t vertexCount;
  std::span<const std::uint32_t> indices;
  bool arrays;
  /// Arrays with shared positions: vertex i's gl_Position and shared varyings are those of
  /// shader.position(positionIndex[i]) (shader.hpp).
  std::span<const std::uint32_t> positionIndex;
  std::uint32_t positionCount;
  bool shared = kSplit && arrays && !positionIndex.empty();
  /// Triangles whose planes are made only where they are visible (setup.hpp, visibility.hpp):
  /// for the visibility buffer, where the varyings of any vertex can be had again at any time
  /// (kept by the vertex stage, or recomputed from the vertex id).
  bool deferred = shadesVisibleOnly<Shader>() && N > 0 && !state.blend && topology == Topology::Triangles &&
                  !state.trace && (!arrays || shared);
  Viewport vp{0, 0, fb.width(), fb.height(), state.samples > 1 ? kSampleMargin : 0};
  ClipPlanes planes = ClipPlanes::forViewport(vp.width, vp.height);
  bool d32f = fb.depthFormat() == DepthFormat::D32F;
  std::size_t perPrim = topology == Topology::Triangles ? 3 : 2;
  int tilesX = (vp.width + kTileSize - 1) / kTileSize, tilesY = (vp.height + kTileSize - 1) / kTileSize;
  std::size_t tileCount = static_cast<std::size_t>(tilesX) * tilesY;
  std::size_t primCount = (arrays ? vertexCount : indices.size()) / perPrim;
  std::size_t chunkCount = (primCount + kChunkPrimitives - 1) / kChunkPrimitives;

  /// Stage 1 of a draw with shared positions, for positions [first, last): the same, with the
  /// shared varyings only.
  void shadePositions(std::uint32_t first, std::uint32_t last, DrawBuffers<N>& buf) const {
    std::uint32_t i = first;
#if defined(NPRT_BUILD_AVX2)
    // Eight at a time where the shader can (shader.hpp, position8: a split shader's).
    if constexpr (kSplit && requires(VertexLanes<N> & l) { shader.position8(0u, l); })
      for (VertexLanes<N> lanes; i + 8 <= last; i += 8) {
        shader.position8(i, lanes);
        detail::storeVertices<Lanes<8>, Shader::kSharedVaryings>(lanes, planes, vp, &buf.verts[i], &buf.projected[i],
                                                                 &buf.outcodes[i]);
      }
#endif
    if constexpr (kSplit)
      for (; i != last; ++i) {
        Vertex& v = buf.verts[i];
        shader.position(i, v.position, v.varying.data());
        buf.outcodes[i] = planes.outcode(v.position);
        if (!buf.outcodes[i]) buf.projected[i] = project(v.position, vp);
      }
  }

  /// Vertex `id` of a draw with shared positions, whole: its position's part, then its own.
  void sharedVertex(const DrawBuffers<N>& buf, std::uint32_t id, float* varyings) const {
    if constexpr (kSplit) {
      std::memcpy(varyings, buf.verts[positionIndex[id]].varying.data(), Shader::kSharedVaryings * sizeof(float));
      shader.varyings(id, varyings);
    }
  }

  /// The varyings of a deferred primitive's vertices, for its planes (visibility.hpp): kept by the
  /// vertex stage, or with shared positions made again (the same pure function of the id) from
  /// the position's part and the corner's own. The record holds the ids that the vertex stage's
  /// arrays are indexed by (with shared positions, the positions'; corner k of triangle t is
  /// vertex 3 t + k): fetching them needs no load of positionIndex first.
  struct VertexSource {
    const DrawCall& call;
    const DrawBuffers<N>& buf;
    static std::uint32_t corner(const DrawCall& c, const SetupTriangle<N>& s, int k) {
      return 3 * (s.primitiveId - c.state.primitiveIdBase) + static_cast<std::uint32_t>(k);
    }
    /// Corner k's varyings: the vertex stage's own (no copy), or made in `scratch` (N floats).
    /// Copies are memcpy of a constant size, which GCC inlines (std::copy_n became a call to memmove).
    const float* get(const SetupTriangle<N>& s, int k, float* scratch) const {
      const Vertex& v = buf.verts[s.vertex[k]];
      if (!call.shared) return v.varying.data();
      if constexpr (kSplit) {
        std::memcpy(scratch, v.varying.data(), Shader::kSharedVaryings * sizeof(float));
        call.shader.varyings(corner(call, s, k), scratch);
      }
      return scratch;
    }
    void prefetch(const SetupTriangle<N>& s) const {
      for (int k = 0; k < 3; ++k) prefetchLine(&buf.verts[s.vertex[k]]); // isa.hpp: kept
      if constexpr (requires { call.shader.prefetchVaryings(0u); })
        if (call.shared) // the three corners' own attributes lie together
          for (int k = 0; k < 3; k += 2) call.shader.prefetchVaryings(corner(call, s, k));
    }
  };

  /// Stage 1 for vertices [first, last): shaded, outcodes, and those inside every clip plane
  /// projected, once.
  void shadeVertices(std::uint32_t first, std::uint32_t last, Vertex* v, ProjectedVertex* p, std::uint32_t* o) const {
    std::uint32_t i = first;
#if defined(NPRT_BUILD_AVX2)
    // Eight at a time where the shader can (shader.hpp, vertex8; vertex.hpp).
    if constexpr (requires(VertexLanes<N> & l) { shader.vertex8(0u, l); })
      for (VertexLanes<N> lanes; i + 8 <= last; i += 8) {
        shader.vertex8(i, lanes);
        detail::storeVertices<Lanes<8>, N>(lanes, planes, vp, v + (i - first), p + (i - first), o + (i - first));
      }
#endif
    for (; i != last; ++i) {
      Vertex& x = v[i - first];
      shader.vertex(i, x.position, x.varying.data());
      o[i - first] = planes.outcode(x.position);
      if (!o[i - first]) p[i - first] = project(x.position, vp);
    }
  }

  /// A chunk's vertices for stage 2: the draw's (indexed), or its own, shaded here (arrays);
  /// vertex i is at [i - base].
  struct ChunkSource {
    const Vertex* verts;
    const ProjectedVertex* projected;
    const std::uint32_t* outcodes;
    std::uint32_t base;
  };
  ChunkSource chunkVertices(const DrawBuffers<N>& buf, std::size_t ch, std::size_t end) const {
    if (!arrays || shared) return {buf.verts.data(), buf.projected.data(), buf.outcodes.data(), 0};
    ChunkVertices<N>& local = ChunkVertices<N>::forThisThread();
    const auto base = static_cast<std::uint32_t>(ch * kChunkPrimitives * perPrim);
    const auto last = static_cast<std::uint32_t>(end * perPrim);
    local.verts.resize(last - base), local.projected.resize(last - base), local.outcodes.resize(last - base);
    shadeVertices(base, last, local.verts.data(), local.projected.data(), local.outcodes.data());
    return {local.verts.data(), local.projected.data(), local.outcodes.data(), base};
  }

  /// Stage 2's records of one chunk as they are made (setUpChunk): each set up in place at the end
  /// of the chunk's records (its planes at the end of the chunk's planes), kept and binned when
  /// setup accepts it; the deferred path's triangles queued and set up four at a time
  /// (setupTriangles, Lanes<4>) when four are, or before any other primitive is (the records stay
  /// in submission order).
  struct ChunkSetup {
    const DrawCall& call;
    typename DrawBuffers<N>::Chunk& chunk;
    const ProjectedVertex* projected;
    bool binning;
    struct Queued {
      std::uint32_t idx[3], primId;
    } queued[4];
    int queuedCount = 0;

    ChunkSetup(const DrawCall& c, typename DrawBuffers<N>::Chunk& ch, const ProjectedVertex* p, bool b)
        : call(c), chunk(ch), projected(p), binning(b) {}
    SetupTriangle<N>& next() { return chunk.setups.emplace_back(); }
    VaryingPlanes<N>& nextPlanes() { return chunk.planes.emplace_back(); }
    void bin(std::size_t r) {
      const SetupTriangle<N>& s = chunk.setups[r];
      if (binning)
        for (int ty = s.minY / kTileSize; ty <= s.maxY / kTileSize; ++ty)
          for (int tx = s.minX / kTileSize; tx <= s.maxX / kTileSize; ++tx)
            chunk.bins[static_cast<std::size_t>(ty) * call.tilesX + tx].push_back(static_cast<std::uint32_t>(r));
    }
    void emit(bool accepted) {
      if (!accepted) return chunk.setups.pop_back();
      bin(chunk.setups.size() - 1);
    }
    void emitWithPlanes(bool accepted) {
      if (!accepted) return chunk.setups.pop_back(), chunk.planes.pop_back();
      chunk.withPlanes.push_back(static_cast<std::uint32_t>(chunk.setups.size() - 1));
      bin(chunk.setups.size() - 1);
    }
    void queue(const std::uint32_t* idx, std::uint32_t primId) {
      queued[queuedCount] = {{idx[0], idx[1], idx[2]}, primId};
      if (++queuedCount == 4) flush();
    }
    void flush() {
#if defined(NPRT_BUILD_AVX2)
      if (!queuedCount) return;
      const ProjectedVertex* v[4][3];
      std::uint32_t ids[4];
      for (int l = 0; l < 4; ++l) {
        const Queued& q = queued[l < queuedCount ? l : 0];
        for (int k = 0; k < 3; ++k) v[l][k] = &projected[q.idx[k]];
        ids[l] = q.primId;
      }
      auto& out = chunk.setups;
      const std::size_t first = out.size();
      // The lines that setup writes of the records eight ahead (their first three: what pass 1
      // reads, then the vertex ids and interpolation's fields), fetched for writing: the
      // records come to 17 MB a frame on the horse, and without it the stores waited for each
      // line's read for ownership (measured: setup 8-14% slower without it).
      constexpr std::size_t kAhead = 8;
      static_assert(sizeof(SetupTriangle<N>) >= 3 * 64);
      if (first + kAhead + 4 <= out.capacity()) // within the allocation (the first frame grows it)
        for (std::size_t r = 0; r < 4; ++r)
          for (int line = 0; line < 3; ++line)
            prefetchLineForWrite(reinterpret_cast<const char*>(out.data() + first + kAhead + r) + 64 * line);
      out.resize(first + static_cast<std::size_t>(queuedCount));
      const unsigned accepted = setupTriangles<Lanes<4>, readsVaryings<Shader>()>(v, queuedCount, call.vp, call.state,
                                                                                  call.d32f, ids, out.data() + first);
      out.resize(first + static_cast<std::size_t>(std::popcount(accepted)));
      std::size_t r = first;
      for (unsigned m = accepted; m; m &= m - 1, ++r) {
        SetupTriangle<N>& s = out[r];
        s.deferred = true;
        for (int k = 0; k < 3; ++k) s.vertex[k] = queued[std::countr_zero(m)].idx[k];
        bin(r);
      }
      queuedCount = 0;
#endif
    }
  };

  /// Sets up primitive t, with vertices idx (into the chunk's vertices, or for shared positions the
  /// positions) of which `any` has the outcode bits, one at a time: a line, a deferred triangle
  /// (its varyings' planes left for later), or a triangle with its planes, clipped first if it
  /// must be.
  void setUpPrimitive(const DrawBuffers<N>& buf, ChunkSetup& out, const ChunkSource& src, const std::uint32_t* idx,
                      std::size_t t, std::uint32_t any, std::uint32_t primId) const {
    const Vertex* cv = src.verts;
    const ProjectedVertex* cp = src.projected;
    if (topology == Topology::Lines) {
      Vertex a = cv[idx[0]], b = cv[idx[1]];
      if (any && !clipLine(a, b, any, planes)) return;
      out.emitWithPlanes(setupLine(a, b, vp, state, d32f, primId, out.next(), out.nextPlanes()));
    } else if (!any && deferred) {
      SetupTriangle<N>& s = out.next();
      const bool accepted = setupTriangleCoverage(cp[idx[0]], cp[idx[1]], cp[idx[2]], vp, state, d32f, primId, s);
      if (accepted) {
        s.deferred = true;
        for (std::size_t k = 0; k < 3; ++k) s.vertex[k] = idx[k]; // with shared positions, the positions'
      }
      out.emit(accepted);
    } else {
      // The vertices whole: the vertex stage's, or with shared positions made here from the
      // position's part and the vertex's own.
      Vertex own[3];
      const Vertex* v[3] = {&cv[idx[0]], &cv[idx[1]], &cv[idx[2]]};
      if (shared)
        for (std::size_t k = 0; k < 3; ++k) {
          own[k].position = cv[idx[k]].position;
          sharedVertex(buf, static_cast<std::uint32_t>(3 * t + k), own[k].varying.data());
          v[k] = &own[k];
        }
      if (!any) {
        out.emitWithPlanes(setupTriangle(cp[idx[0]], cp[idx[1]], cp[idx[2]], *v[0], *v[1], *v[2], vp, state, d32f,
                                         primId, out.next(), out.nextPlanes()));
      } else {
        const ClipPolygon<N> poly = clipTriangle(*v[0], *v[1], *v[2], any, planes);
        for (int k = 1; k + 1 < poly.count; ++k)
          out.emitWithPlanes(setupTriangle(poly.v[0], poly.v[k], poly.v[k + 1], vp, state, d32f, primId, out.next(),
                                           out.nextPlanes()));
      }
    }
  }

  /// Stage 2 for chunk ch into buf.chunks[slot]: primitive assembly, culling by outcodes, clipping
  /// (clip.hpp), setup (setup.hpp, setup_line.hpp), and, with `binning`, the tiles each touches.
  void setUpChunk(DrawBuffers<N>& buf, std::size_t ch, std::size_t slot, bool binning) const {
    auto& chunk = buf.chunks[slot];
    chunk.setups.clear(), chunk.planes.clear(), chunk.withPlanes.clear();
    if (chunk.bins.size() < tileCount) chunk.bins.resize(tileCount);
    for (std::size_t b = 0; b < tileCount; ++b) chunk.bins[b].clear();
    const std::size_t end = std::min(primCount, (ch + 1) * kChunkPrimitives);
    const ChunkSource src = chunkVertices(buf, ch, end);
    ChunkSetup out{*this, chunk, src.projected, binning};
    const bool gathered = !arrays || shared; // positions fetched through indices
    const std::span<const std::uint32_t> gather = shared ? positionIndex : indices;
    const std::uint32_t gatherCount = shared ? positionCount : vertexCount;
    for (std::size_t t = ch * kChunkPrimitives; t < end; ++t) {
      std::uint32_t sequential[3];
      const std::uint32_t* idx = sequential;
      if (!gathered) {
        for (std::size_t k = 0; k < perPrim; ++k)
          sequential[k] = static_cast<std::uint32_t>(perPrim * t + k - src.base);
      } else {
        idx = &gather[perPrim * t];
        // Vertices are fetched in index order, which need not follow memory order: what setup
        // reads of them, ahead (a deferred triangle's varyings only if it is clipped: not ahead,
        // which on a mesh larger than the caches doubled the memory traffic of setup).
        if (t + 8 < end)
          for (std::size_t k = 0; k < perPrim; ++k)
            if (const std::uint32_t i = idx[8 * perPrim + k]; i < gatherCount) {
              if (!deferred) prefetchLine(&src.verts[i]);
              prefetchLine(&src.projected[i]);
              prefetchLine(&src.outcodes[i]);
            }
      }
      // From here on idx[k] indexes the chunk's vertices (base is 0 for indexed draws), or for
      // shared positions the positions.
      bool valid = true;
      std::uint32_t all = ~0u, any = 0;
      for (std::size_t k = 0; k < perPrim; ++k) {
        valid = valid && (!gathered || idx[k] < gatherCount);
        if (!valid) break;
        all &= src.outcodes[idx[k]];
        any |= src.outcodes[idx[k]];
      }
      if (!valid || all) continue; // out of range, or all vertices outside one plane
      const auto primId = static_cast<std::uint32_t>(t) + state.primitiveIdBase;
      if (!any && deferred && kWideSetup) {
        out.queue(idx, primId);
        continue;
      }
      out.flush();
      setUpPrimitive(buf, out, src, idx, t, any, primId);
    }
    out.flush();
    // The planes have moved as the chunk's planes grew.
    for (std::size_t j = 0; j < chunk.withPlanes.size(); ++j)
      chunk.setups[chunk.withPlanes[j]].setPlanes(chunk.planes[j]);
  }

  /// Stage 3 for tile b: its primitives of the batch's chunks in submission order, cleared first
  /// when the draw clears (in the first batch), through the visibility buffer where the shader
  /// allows it, else fragment by fragment.
  void rasterizeTile(const DrawBuffers<N>& buf, std::size_t b, std::size_t batchCount, bool clear) const {
    const int tx = static_cast<int>(b % tilesX), ty = static_cast<int>(b / tilesX);
    const Tile tile{tx * kTileSize, ty * kTileSize, std::min((tx + 1) * kTileSize, vp.width),
                    std::min((ty + 1) * kTileSize, vp.height)};
    auto& prims = tilePrimitives<N>();
    prims.clear();
    for (std::size_t slot = 0; slot < batchCount; ++slot) {
      const auto& chunk = buf.chunks[slot];
      for (std::uint32_t i : chunk.bins[b]) prims.push_back(&chunk.setups[i]);
    }
    // A tile known to hold the clear's values already is not written again (draw(), below);
    // one drawn into is no longer known to. Each sample's framebuffer keeps its own.
    auto clearOf = [&](Framebuffer& target) {
      std::uint8_t& clean = target.cleanTiles().tile[b];
      const bool clearIt = clear && !clean;
      if (!prims.empty())
        clean = 0;
      else if (clear)
        clean = 1;
      return clearIt;
    };
    if (state.samples == 1) return rasterizeSample(prims, tile, state, fb, buf, clearOf(fb), nullptr, 0);
    SampleReuse& reuse = SampleReuse::forThisThread();
    for (int k = 0; k < state.samples; ++k) {
      DrawState at = state;
      at.sampleX = kSamplePositions4[k].x, at.sampleY = kSamplePositions4[k].y;
      Framebuffer& target = k == 0 ? fb : *state.moreSamples[k - 1];
      rasterizeSample(prims, tile, at, target, buf, clearOf(target), &reuse, k);
    }
    reuse.forget();
  }

  /// One sample of tile `tile` (the only one without multisampling) into `target`, cleared first
  /// when `clearIt`.
  void rasterizeSample(std::span<const SetupTriangle<N>* const> prims, const Tile& tile, const DrawState& state,
                       Framebuffer& target, const DrawBuffers<N>& buf, bool clearIt, SampleReuse* reuse,
                       int sample) const {
    DrawStats* stats = state.stats;
    if (clearIt) {
      const auto c0 = stats ? nowNs() : 0;
      clearTile(target, tile, *state.clear, prims.empty());
      if (stats) stats->clearNs += nowNs() - c0;
    }
    if constexpr (shadesVisibleOnly<Shader>()) {
      if (!state.blend && topology == Topology::Triangles) {
        TileCounts counts;
        counts.timed = stats != nullptr;
        rasterizeTileVisible<Shader>(prims, tile, state, shader, target, counts, VertexSource{*this, buf}, reuse,
                                     sample);
        if (stats) {
          stats->fragments += counts.fragments;
          stats->depthPassed += counts.depthPassed;
          stats->shaded += counts.shaded;
          stats->coverageNs += counts.coverageNs;
          stats->planesNs += counts.planesNs;
          stats->shadingNs += counts.shadingNs;
        }
        return;
      }
    }
    const auto r0 = stats ? nowNs() : 0;
    for (const SetupTriangle<N>* s : prims) rasterizeTriangle(*s, tile, state, shader, target);
    if (stats) stats->coverageNs += nowNs() - r0;
  }

  /// The pixel trace (trace.hpp): only its pixel, every primitive of the chunks in submission order.
  void tracePixel(const DrawBuffers<N>& buf, std::size_t batchCount) const {
    PixelTrace& tr = *state.trace;
    const std::size_t first = tr.fragments.size();
    const Tile pixel{tr.x, tr.y, tr.x + 1, tr.y + 1};
    if (tr.x >= 0 && tr.y >= 0 && tr.x < vp.width && tr.y < vp.height)
      for (std::size_t ch = 0; ch < batchCount; ++ch)
        for (const auto& s : buf.chunks[ch].setups)
          if (s.minX <= tr.x && tr.x <= s.maxX && s.minY <= tr.y && tr.y <= s.maxY)
            rasterizeTriangle<Shader, true>(s, pixel, state, shader, fb, &tr);
    for (std::size_t k = first; k < tr.fragments.size(); ++k) { // the primitive's own vertices
      TracedFragment& f = tr.fragments[k];
      f.line = topology == Topology::Lines;
      f.vertexCount = static_cast<int>(perPrim);
      const std::size_t t = f.primitiveId - state.primitiveIdBase;
      for (std::size_t v = 0; v < perPrim; ++v) {
        const auto i = static_cast<std::uint32_t>(arrays ? perPrim * t + v : indices[perPrim * t + v]);
        f.vertex[v] = i;
        if (arrays) { // not kept by the draw: shaded again, the same pure function of the vertex id
          ClipVertex<N> cv;
          shader.vertex(i, cv.position, cv.varying.data());
          f.clip[v] = cv.position;
        } else {
          f.clip[v] = buf.verts[i].position;
        }
        const WindowVertex w = toWindow(f.clip[v], vp);
        f.window[v] = {w.x, w.y, w.z};
        f.fixedX[v] = snap(w.x), f.fixedY[v] = snap(w.y);
      }
    }
    ++tr.draws;
  }
};

} // namespace detail

/// glDrawElements(GL_TRIANGLES or GL_LINES, indices) with `shader` over vertices 0..vertexCount-1,
/// or, with `arrays`, glDrawArrays(mode, 0, vertexCount) (primitive t = the next perPrim vertices;
/// `indices` unused). An index out of range drops its primitive (GL leaves the result undefined).
/// With `positionIndex` (arrays only, a shader that splitsVertexStage()), positions are shared.
template <class Shader> void draw(Framebuffer& fb, const DrawState& state, const Shader& shader, Topology topology,
                                  std::uint32_t vertexCount, std::span<const std::uint32_t> indices,
                                  bool arrays = false, std::span<const std::uint32_t> positionIndex = {},
                                  std::uint32_t positionCount = 0) {
  using Clock = std::chrono::steady_clock;
  const detail::DrawCall<Shader> call{fb,      state,  shader,        topology,     vertexCount,
                                      indices, arrays, positionIndex, positionCount};
  DrawStats* stats = state.stats;
  auto lap = [stats, t = Clock::now()](double DrawStats::*field) mutable {
    if (!stats) return;
    const auto now = Clock::now();
    stats->*field += std::chrono::duration<double, std::milli>(now - t).count();
    t = now;
  };
  DrawBuffers<Shader::kVaryings>& buf = DrawBuffers<Shader::kVaryings>::forThisThread();

  // 1. Vertex stage, every vertex once, for indexed draws (a vertex is shared by several
  // primitives). A drawArrays call shades each chunk's vertices in the task that sets up the
  // chunk (stage 2) instead: the same values, no array of the whole draw's vertices (for the
  // pencil style's per-corner vertices, 276 bytes a triangle), and still in cache when used.
  if (call.shared) {
    buf.verts.resize(positionCount);
    buf.projected.resize(positionCount);
    buf.outcodes.resize(positionCount);
    parallel::forRange<std::uint32_t>(0, positionCount, 1024,
                                      [&](const auto& r) { call.shadePositions(r.begin(), r.end(), buf); });
  } else if (!arrays) {
    buf.verts.resize(vertexCount);
    buf.projected.resize(vertexCount);
    buf.outcodes.resize(vertexCount);
    parallel::forRange<std::uint32_t>(0, vertexCount, 1024, [&](const auto& r) {
      call.shadeVertices(r.begin(), r.end(), buf.verts.data() + r.begin(), buf.projected.data() + r.begin(),
                         buf.outcodes.data() + r.begin());
    });
  }
  lap(&DrawStats::vertexMs);

  // 2. and 3. in batches of chunks, each set up, binned and rasterized before the next: the memory
  // of setups and bins is bounded by a batch, not by the draw (llvmpipe flushes its scene when its
  // bins fill, lp_scene.c, for the same reason). Tiles draw batch after batch, so each pixel still
  // sees the primitives in submission order. A traced draw is one batch (a pixel's whole history).
  const std::size_t chunkCount = call.chunkCount;
  const std::size_t batchChunks =
      state.trace ? std::max<std::size_t>(chunkCount, 1) : std::max<std::size_t>(state.batchChunks, 1);
  if (buf.chunks.size() < std::min(chunkCount, batchChunks)) buf.chunks.resize(std::min(chunkCount, batchChunks));
  if (stats) {
    ++stats->draws;
    stats->vertices += vertexCount;
    stats->primitives += call.primCount;
  }
  // The tiles known to hold nothing but the clear's values (framebuffer.hpp, CleanTiles): those
  // that the last clear to the same values wrote and nothing has drawn into since, which a clear
  // need not write again. On a frame drawn like the one before it (a viewer's, the benchmark's)
  // those are its empty tiles, whose clear, with streaming stores, waited on the memory's write
  // bandwidth: 0.6 ms of the horse's 1080p frame at one thread, half its tiles. GPUs keep such
  // fast-clear state too; llvmpipe writes every tile's clear (lp_rast_clear_color).
  for (int k = 0; k < state.samples; ++k) {
    Framebuffer& target = k == 0 ? fb : *state.moreSamples[k - 1];
    Framebuffer::CleanTiles& clean = target.cleanTiles();
    if (!clean.known || clean.tile.size() != call.tileCount) {
      clean.tile.assign(call.tileCount, 0);
      clean.known = true;
    }
    if (state.clear) {
      const detail::ClearBits bits = detail::clearBits(target, *state.clear);
      if (clean.colour != bits.colour || clean.depth != bits.depth) {
        std::fill(clean.tile.begin(), clean.tile.end(), std::uint8_t{0});
        clean.colour = bits.colour, clean.depth = bits.depth;
      }
    }
  }
  for (std::size_t firstChunk = 0; firstChunk < chunkCount || firstChunk == 0; firstChunk += batchChunks) {
    const std::size_t batchCount = std::min(batchChunks, chunkCount - firstChunk);
    parallel::forEach(std::size_t{0}, batchCount,
                      [&](std::size_t slot) { call.setUpChunk(buf, firstChunk + slot, slot, !state.trace); });
    lap(&DrawStats::setupMs);

    if (state.trace) {
      if (state.clear) fb.clear(state.clear->colour, state.clear->depth);
      call.tracePixel(buf, batchCount);
      return;
    }
    if (stats)
      for (std::size_t slot = 0; slot < batchCount; ++slot) {
        stats->setUp += buf.chunks[slot].setups.size();
        for (std::size_t b = 0; b < call.tileCount; ++b) stats->binned += buf.chunks[slot].bins[b].size();
      }
    parallel::forEach(std::size_t{0}, call.tileCount,
                      [&](std::size_t b) { call.rasterizeTile(buf, b, batchCount, state.clear && firstChunk == 0); });
    lap(&DrawStats::rasterMs);
  }
}

template <class Shader> void drawTriangles(Framebuffer& fb, const DrawState& state, const Shader& shader,
                                           std::uint32_t vertexCount, std::span<const std::uint32_t> indices) {
  draw(fb, state, shader, Topology::Triangles, vertexCount, indices);
}

/// glDrawArrays(GL_TRIANGLES, 0, vertexCount): triangle t is vertices 3t, 3t + 1, 3t + 2.
template <class Shader>
void drawTriangleArrays(Framebuffer& fb, const DrawState& state, const Shader& shader, std::uint32_t vertexCount) {
  draw(fb, state, shader, Topology::Triangles, vertexCount, {}, true);
}

/// glDrawArrays(GL_TRIANGLES, 0, positionIndex.size()) of vertices that share positions (a mesh's
/// vertices split per face corner, for attributes of their own): vertex i's gl_Position and shared
/// varyings are shader.position(positionIndex[i])'s, its own varyings shader.varyings(i)
/// (shader.hpp). Each position goes through the vertex stage once; the image is that of
/// drawTriangleArrays.
template <class Shader>
void drawTriangleArraysSharedPositions(Framebuffer& fb, const DrawState& state, const Shader& shader,
                                       std::span<const std::uint32_t> positionIndex, std::uint32_t positionCount) {
  static_assert(splitsVertexStage<Shader>());
  draw(fb, state, shader, Topology::Triangles, static_cast<std::uint32_t>(positionIndex.size()), {}, true,
       positionIndex, positionCount);
}

/// glDrawArrays(GL_LINES, 0, vertexCount): segment t is vertices 2t, 2t + 1.
template <class Shader>
void drawLineArrays(Framebuffer& fb, const DrawState& state, const Shader& shader, std::uint32_t vertexCount) {
  draw(fb, state, shader, Topology::Lines, vertexCount, {}, true);
}

template <class Shader> void drawLines(Framebuffer& fb, const DrawState& state, const Shader& shader,
                                       std::uint32_t vertexCount, std::span<const std::uint32_t> indices) {
  draw(fb, state, shader, Topology::Lines, vertexCount, indices);
}

} // namespace NPRT_ISA
} // namespace nprt::raster
