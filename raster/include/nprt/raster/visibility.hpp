#pragma once
// Rasterization of one screen tile through a visibility buffer, for shaders without side effects
// (shader.hpp, kNoSideEffects). Pass 1 runs coverage and the depth test for the tile's primitives
// in submission order and records, per pixel, the last primitive that wrote it; pass 2 runs the
// fragment stage once per written pixel, with that primitive's interpolants at that pixel. Without
// blending or discard, a pixel's final colour and primitive id are those of its last written
// fragment, and every value here is computed by the same formulas, in the same order, as the
// per-quad path of rasterize.hpp: the image is the same bit for bit. What changes is the work: a
// fragment that a later one overwrites is never shaded, nor are helper lanes (the horse at 1080p,
// no culling: 600,724 shaded lanes per frame before, 171,936 now, one per covered pixel).
//
// Coverage of small primitives (setup.hpp, kSmallExtent) runs on 32-bit edge functions, four
// pixels of a row at a time; larger ones on the exact 64-bit functions, pixel by pixel.

#include "nprt/raster/framebuffer.hpp"
#include "nprt/raster/isa.hpp"
#include "nprt/raster/rasterize.hpp"
#include "nprt/raster/setup.hpp"
#include "nprt/raster/shader.hpp"

#include <emmintrin.h>

#include <cstdint>
#include <span>

namespace nprt::raster {
inline namespace NPRT_ISA {

inline constexpr int kTileSize = 64;

/// Per-thread scratch of one tile: who owns each pixel, and the pixels written, in the order they
/// were first written (pass 2 visits only those, and resets only those).
struct TileVisibility {
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  std::uint32_t owner[kTileSize * kTileSize];
  std::uint16_t written[kTileSize * kTileSize];
  int count = 0;
  TileVisibility() {
    for (std::uint32_t& o : owner) o = kNone;
  }
  static TileVisibility& forThisThread() {
    thread_local TileVisibility v;
    return v;
  }
};

/// Per-tile counts of the fragment work (stats.hpp).
struct TileCounts {
  std::uint64_t fragments = 0, depthPassed = 0, shaded = 0;
};

namespace detail {

/// Pass 1 for one primitive of index `index` in the tile's list: coverage, depth test, depth
/// write, and ownership of the pixels it writes.
template <int N> void resolveVisibility(const SetupTriangle<N>& t, std::uint32_t index, const Tile& tile,
                                        const DrawState& state, Framebuffer& fb, TileVisibility& vis,
                                        TileCounts& counts) {
  const int x0 = std::max(t.minX, tile.x0), x1 = std::min(t.maxX + 1, tile.x1);
  const int y0 = std::max(t.minY, tile.y0), y1 = std::min(t.maxY + 1, tile.y1);
  if (x0 >= x1 || y0 >= y1) return;
  const bool d32f = fb.depthFormat() == DepthFormat::D32F;
  std::uint32_t* depth = fb.depthStorage().data();
  const int width = fb.width();

  // Depth is z0 + dzdx (x - x0) + dzdy (y - y0), summed in that order (rasterize.hpp): the x term
  // per column, the y term per row, one addition per pixel.
  double zx[kTileSize];
  for (int px = x0; px < x1; ++px) zx[px - x0] = t.z0 + t.dzdx * (double(static_cast<float>(px) + 0.5F) - t.x0);

  auto fragment = [&](int px, int py, double zy) {
    ++counts.fragments;
    const std::uint32_t zv = depthValue(d32f, zx[px - x0] + zy);
    const std::size_t i = static_cast<std::size_t>(py) * width + px;
    if (state.depthTest && !depthPasses(state.depthFunc, d32f, zv, depth[i])) return;
    ++counts.depthPassed;
    if (state.depthTest && state.depthWrite) depth[i] = zv;
    const int local = (py - tile.y0) * kTileSize + (px - tile.x0);
    if (vis.owner[local] == TileVisibility::kNone) vis.written[vis.count++] = static_cast<std::uint16_t>(local);
    vis.owner[local] = index;
  };

  const int edges = t.line ? 4 : 3;
  if (t.small) {
    // Four lanes of a row: E(x0 + lane) = E(x0) + lane * stepX, exact in 32 bits (setup.hpp).
    __m128i row[4], step4[4];
    for (int e = 0; e < 4; ++e) {
      const Edge& g = t.edgeAt(e < edges ? e : 0);
      const auto sx = static_cast<std::int32_t>(g.stepX);
      const auto start = static_cast<std::int32_t>(g.c + g.stepX * x0 + g.stepY * y0);
      row[e] = _mm_add_epi32(_mm_set1_epi32(start), _mm_setr_epi32(0, sx, 2 * sx, 3 * sx));
      step4[e] = _mm_set1_epi32(4 * sx);
    }
    __m128i stepY[4];
    for (int e = 0; e < 4; ++e) stepY[e] = _mm_set1_epi32(static_cast<std::int32_t>(t.edgeAt(e < edges ? e : 0).stepY));
    for (int py = y0; py < y1; ++py) {
      const double zy = t.dzdy * (double(static_cast<float>(py) + 0.5F) - t.y0);
      __m128i E[4] = {row[0], row[1], row[2], row[3]};
      for (int px = x0; px < x1; px += 4) {
        // Inside where every edge function is >= 0: no sign bit in their OR.
        __m128i any = _mm_or_si128(_mm_or_si128(E[0], E[1]), E[2]);
        if (edges == 4) any = _mm_or_si128(any, E[3]);
        unsigned mask = ~static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(any))) & 0xFu;
        if (x1 - px < 4) mask &= (1u << (x1 - px)) - 1u;
        for (; mask; mask &= mask - 1) fragment(px + __builtin_ctz(mask), py, zy);
        for (int e = 0; e < 4; ++e) E[e] = _mm_add_epi32(E[e], step4[e]);
      }
      for (int e = 0; e < 4; ++e) row[e] = _mm_add_epi32(row[e], stepY[e]);
    }
    return;
  }
  std::int64_t row[4];
  for (int e = 0; e < 4; ++e) row[e] = t.edgeAt(e).c + t.edgeAt(e).stepX * x0 + t.edgeAt(e).stepY * y0;
  for (int py = y0; py < y1; ++py) {
    const double zy = t.dzdy * (double(static_cast<float>(py) + 0.5F) - t.y0);
    std::int64_t E[4] = {row[0], row[1], row[2], row[3]};
    for (int px = x0; px < x1; ++px) {
      if ((E[0] | E[1] | E[2] | E[3]) >= 0) fragment(px, py, zy);
      for (int e = 0; e < 4; ++e) E[e] += t.edgeAt(e).stepX;
    }
    for (int e = 0; e < 4; ++e) row[e] += t.edgeAt(e).stepY;
  }
}

/// One lane of pass 2: the interpolants of primitive t at pixel (px, py), as rasterize.hpp
/// computes them for a quad lane.
template <int N, int L>
void interpolateLane(const SetupTriangle<N>& t, int px, int py, FragmentLanes<N, L>& q, int lane) {
  const float fx = static_cast<float>(px) + 0.5F, fy = static_cast<float>(py) + 0.5F;
  const float dx = fx - t.x0, dy = fy - t.y0;
  const float l1 = t.b1x * dx + t.b1y * dy, l2 = t.b2x * dx + t.b2y * dy;
  const float l0 = 1.0F - l1 - l2;
  q.fragCoordX[lane] = fx;
  q.fragCoordY[lane] = fy;
  q.fragDepth[lane] = static_cast<float>(t.z0 + t.dzdx * (double(fx) - t.x0) + t.dzdy * (double(fy) - t.y0));
  q.primitiveId[lane] = t.primitiveId;
  q.frontFacing[lane] = t.frontFacing;
  const float p0 = l0 * t.invW[0], p1 = l1 * t.invW[1], p2 = l2 * t.invW[2];
  const float inv = 1.0F / (p0 + p1 + p2);
  const float w1 = p1 * inv, w2 = p2 * inv;
  for (int k = 0; k < N; ++k) q.varying[k][lane] = t.v0[k] + w1 * t.d1[k] + w2 * t.d2[k];
}

} // namespace detail

/// Rasterizes the primitives of one tile, in order, through the visibility buffer (see above).
/// Requires shadesVisibleOnly<Shader>() and no blending.
template <class Shader> void rasterizeTileVisible(std::span<const SetupTriangle<Shader::kVaryings>* const> prims,
                                                  const Tile& tile, const DrawState& state, const Shader& shader,
                                                  Framebuffer& fb, TileCounts& counts) {
  constexpr int N = Shader::kVaryings;
  static_assert(shadesVisibleOnly<Shader>());
  TileVisibility& vis = TileVisibility::forThisThread();
  vis.count = 0;
  for (std::size_t k = 0; k < prims.size(); ++k) {
    if (k + 6 < prims.size()) {
      __builtin_prefetch(prims[k + 6]);
      __builtin_prefetch(reinterpret_cast<const char*>(prims[k + 6]) + 64);
    }
    detail::resolveVisibility(*prims[k], static_cast<std::uint32_t>(k), tile, state, fb, vis, counts);
  }

  // Pass 2: the written pixels, kLanes at a time.
  Rgba8* colour = fb.colours().data();
  std::uint32_t* prim = fb.primitiveIdStorage().empty() ? nullptr : fb.primitiveIdStorage().data();
  const int width = fb.width();
  if (!state.colourWrite) { // primitive ids only: nothing to interpolate
    for (int w = 0; w < vis.count; ++w) {
      const int local = vis.written[w];
      if (prim)
        prim[static_cast<std::size_t>(tile.y0 + local / kTileSize) * width + tile.x0 + local % kTileSize] =
            prims[vis.owner[local]]->primitiveId;
      vis.owner[local] = TileVisibility::kNone;
    }
    return;
  }
  constexpr int L = shaderLanes<Shader>();
  FragmentLanes<N, L> q;
  std::size_t at[L];
  int lanes = 0;
  auto flush = [&] {
    // Unused lanes repeat lane 0, so the shader sees only real fragments.
    for (int l = lanes; l < L; ++l) {
      for (int k = 0; k < N; ++k) q.varying[k][l] = q.varying[k][0];
      q.fragCoordX[l] = q.fragCoordX[0], q.fragCoordY[l] = q.fragCoordY[0], q.fragDepth[l] = q.fragDepth[0];
      q.primitiveId[l] = q.primitiveId[0], q.frontFacing[l] = q.frontFacing[0];
    }
    q.coverage = static_cast<std::uint8_t>((1u << lanes) - 1u);
    if constexpr (L == 8) {
      Rgba8 out[8];
      shader.fragment8(q, out);
      for (int l = 0; l < lanes; ++l) colour[at[l]] = out[l];
    } else {
      glm::vec4 out[4];
      (void)shader.fragment(q, out);
      for (int l = 0; l < lanes; ++l)
        colour[at[l]] = {toUnorm8(out[l].r), toUnorm8(out[l].g), toUnorm8(out[l].b), toUnorm8(out[l].a)};
    }
    if (prim)
      for (int l = 0; l < lanes; ++l) prim[at[l]] = q.primitiveId[l];
    counts.shaded += static_cast<std::uint64_t>(lanes);
    lanes = 0;
  };
  for (int w = 0; w < vis.count; ++w) {
    if (w + 8 < vis.count) { // the interpolation half of the owner's record (setup.hpp)
      const char* ahead = reinterpret_cast<const char*>(prims[vis.owner[vis.written[w + 8]]]);
      __builtin_prefetch(ahead + 128);
      __builtin_prefetch(ahead + 192);
    }
    const int local = vis.written[w];
    const int px = tile.x0 + local % kTileSize, py = tile.y0 + local / kTileSize;
    detail::interpolateLane(*prims[vis.owner[local]], px, py, q, lanes);
    vis.owner[local] = TileVisibility::kNone;
    at[lanes++] = static_cast<std::size_t>(py) * width + px;
    if (lanes == L) flush();
  }
  if (lanes > 0) flush();
}

} // namespace NPRT_ISA
} // namespace nprt::raster
