#pragma once
// glDrawElements(GL_TRIANGLES / GL_LINES) on the CPU: the pipeline, stage by stage.
//   1. vertex stage     every vertex once, in parallel (a pure function of the vertex id)
//   2. primitive stage  chunks of primitives in parallel: clip (clip.hpp), set up (setup.hpp);
//                       chunk results are concatenated in submission order
//   3. binning          each set-up primitive into the 64x64 tiles its bounding box touches, in order
//   4. rasterization    tiles in parallel; within a tile, triangles in submission order
//                       (rasterize.hpp)
// Every pixel is written by one tile, and within it in submission order, so the image is
// bit-identical for every thread count and every run (ARCHITECTURE.md, "Threads and determinism").

#include "nprt/raster/clip.hpp"
#include "nprt/raster/framebuffer.hpp"
#include "nprt/raster/rasterize.hpp"
#include "nprt/raster/setup.hpp"
#include "nprt/raster/shader.hpp"
#include "nprt/raster/state.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <span>
#include <vector>

namespace nprt::raster {

inline constexpr int kTileSize = 64;

/// The buffers of a draw call, kept between calls (per thread and varying count) so that a frame
/// allocates nothing once warm: fresh pages cost more than the rasterization itself (measured on
/// this machine: 30% of a frame in the kernel's page-fault path before this).
template <int N> struct DrawBuffers {
  std::vector<ClipVertex<N>> verts;
  std::vector<std::uint32_t> outcodes;
  std::vector<std::vector<SetupTriangle<N>>> setups;      ///< per chunk of primitives
  std::vector<std::vector<const SetupTriangle<N>*>> bins; ///< per tile

  static DrawBuffers& forThisThread() {
    thread_local DrawBuffers buffers;
    return buffers;
  }
};

enum class Topology { Triangles, Lines };

/// glDrawElements(GL_TRIANGLES or GL_LINES, indices) with `shader` over vertices 0..vertexCount-1.
/// An index out of range drops its primitive (GL leaves the result undefined).
template <class Shader> void draw(Framebuffer& fb, const DrawState& state, const Shader& shader, Topology topology,
                                  std::uint32_t vertexCount, std::span<const std::uint32_t> indices) {
  constexpr int N = Shader::kVaryings;
  using Vertex = ClipVertex<N>;
  const Viewport vp{0, 0, fb.width(), fb.height()};
  const ClipPlanes planes = ClipPlanes::forViewport(vp.width, vp.height);
  const bool d32f = fb.depthFormat() == DepthFormat::D32F;
  const std::size_t perPrim = topology == Topology::Triangles ? 3 : 2;

  DrawBuffers<N>& buf = DrawBuffers<N>::forThisThread();
  auto& verts = buf.verts;
  auto& outcodes = buf.outcodes;
  verts.resize(vertexCount);
  outcodes.resize(vertexCount);

  // 1. Vertex stage.
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, vertexCount, 1024), [&](const auto& r) {
    for (std::uint32_t i = r.begin(); i != r.end(); ++i) {
      shader.vertex(i, verts[i].position, verts[i].varying.data());
      outcodes[i] = planes.outcode(verts[i].position);
    }
  });

  // 2. Primitive stage, in chunks whose outputs keep submission order.
  const std::size_t primCount = indices.size() / perPrim;
  constexpr std::size_t kChunk = 2048;
  const std::size_t chunks = (primCount + kChunk - 1) / kChunk;
  auto& setups = buf.setups;
  if (setups.size() < chunks) setups.resize(chunks);
  tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t ch) {
    auto& out = setups[ch];
    out.clear();
    const std::size_t end = std::min(primCount, (ch + 1) * kChunk);
    SetupTriangle<N> s;
    for (std::size_t t = ch * kChunk; t < end; ++t) {
      const std::uint32_t* idx = &indices[perPrim * t];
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
        if (setupLine(a, b, vp, state, d32f, primId, s)) out.push_back(s);
      } else if (!any) {
        if (setupTriangle(verts[idx[0]], verts[idx[1]], verts[idx[2]], vp, state, d32f, primId, s)) out.push_back(s);
      } else {
        const ClipPolygon<N> poly = clipTriangle(verts[idx[0]], verts[idx[1]], verts[idx[2]], any, planes);
        for (int k = 1; k + 1 < poly.count; ++k)
          if (setupTriangle(poly.v[0], poly.v[k], poly.v[k + 1], vp, state, d32f, primId, s)) out.push_back(s);
      }
    }
  });

  // Debugging: only the traced pixel, every primitive in submission order (trace.hpp).
  if (state.trace) {
    PixelTrace& tr = *state.trace;
    const std::size_t first = tr.fragments.size();
    const Tile pixel{tr.x, tr.y, tr.x + 1, tr.y + 1};
    if (tr.x >= 0 && tr.y >= 0 && tr.x < vp.width && tr.y < vp.height)
      for (std::size_t ch = 0; ch < chunks; ++ch)
        for (const SetupTriangle<N>& s : setups[ch])
          if (s.minX <= tr.x && tr.x <= s.maxX && s.minY <= tr.y && tr.y <= s.maxY)
            rasterizeTriangle<Shader, true>(s, pixel, state, shader, fb, &tr);
    for (std::size_t k = first; k < tr.fragments.size(); ++k) { // the primitive's own vertices
      TracedFragment& f = tr.fragments[k];
      f.line = topology == Topology::Lines;
      f.vertexCount = static_cast<int>(perPrim);
      const std::uint32_t* idx = &indices[perPrim * (f.primitiveId - state.primitiveIdBase)];
      for (std::size_t v = 0; v < perPrim; ++v) {
        f.vertex[v] = idx[v];
        f.clip[v] = verts[idx[v]].position;
        const WindowVertex w = toWindow(f.clip[v], vp);
        f.window[v] = {w.x, w.y, w.z};
        f.fixedX[v] = snap(w.x), f.fixedY[v] = snap(w.y);
      }
    }
    ++tr.draws;
    return;
  }

  // 3. Binning.
  const int tilesX = (vp.width + kTileSize - 1) / kTileSize, tilesY = (vp.height + kTileSize - 1) / kTileSize;
  auto& bins = buf.bins;
  const std::size_t tileCount = static_cast<std::size_t>(tilesX) * tilesY;
  if (bins.size() < tileCount) bins.resize(tileCount);
  for (std::size_t b = 0; b < tileCount; ++b) bins[b].clear();
  for (std::size_t ch = 0; ch < chunks; ++ch)
    for (const SetupTriangle<N>& s : setups[ch])
      for (int ty = s.minY / kTileSize; ty <= s.maxY / kTileSize; ++ty)
        for (int tx = s.minX / kTileSize; tx <= s.maxX / kTileSize; ++tx)
          bins[static_cast<std::size_t>(ty) * tilesX + tx].push_back(&s);

  // 4. Rasterization, one tile per task.
  tbb::parallel_for(std::size_t{0}, tileCount, [&](std::size_t b) {
    const int tx = static_cast<int>(b % tilesX), ty = static_cast<int>(b / tilesX);
    const Tile tile{tx * kTileSize, ty * kTileSize, std::min((tx + 1) * kTileSize, vp.width),
                    std::min((ty + 1) * kTileSize, vp.height)};
    for (const SetupTriangle<N>* s : bins[b]) rasterizeTriangle(*s, tile, state, shader, fb);
  });
}

template <class Shader> void drawTriangles(Framebuffer& fb, const DrawState& state, const Shader& shader,
                                           std::uint32_t vertexCount, std::span<const std::uint32_t> indices) {
  draw(fb, state, shader, Topology::Triangles, vertexCount, indices);
}

template <class Shader> void drawLines(Framebuffer& fb, const DrawState& state, const Shader& shader,
                                       std::uint32_t vertexCount, std::span<const std::uint32_t> indices) {
  draw(fb, state, shader, Topology::Lines, vertexCount, indices);
}

} // namespace nprt::raster
