#pragma once
// Rasterization of one screen tile through a visibility buffer, for shaders without side effects
// (shader.hpp, kNoSideEffects). Pass 1 runs coverage and the depth test for the tile's primitives
// in submission order and records, per pixel, the last primitive that wrote it; pass 2 runs the
// fragment stage once per written pixel, with that primitive's interpolants at that pixel. Without
// blending or discard, a pixel's final colour and primitive id are those of its last written
// fragment, and every value here is computed by the same formulas, in the same order, as the
// per-quad path of rasterize.hpp: the image is the same bit for bit. What changes is the work: a
// fragment that a later one overwrites is never shaded, nor are helper lanes (the horse at 1080p,
// no culling: 600,724 shaded lanes per frame before, 171,936 now, one per covered pixel). Nor are
// the varying planes of a deferred triangle (setup.hpp) made unless it owns a pixel: about 40,000
// of the horse's 96,966.
//
// Coverage of small primitives (setup.hpp, kSmallExtent) runs on 32-bit edge functions, four
// pixels of a row at a time (eight, with the depth test, in the AVX2 build: a row's eight, or two
// rows of four for bounds at most 4 pixels wide); larger ones on the exact 64-bit functions, pixel
// by pixel. Pass 2 takes kLanes pixels at once (shader.hpp), and in the AVX2 build lists the
// written pixels eight owners at a time (compressLanes) and interpolates eight at once
// (`interpolate`, one template over the lane width: the same operations, lane for lane); with
// colour writes off it only writes
// primitive ids, eight pixels at a time in the AVX2 build (writePrimitiveIds).

#include "nprt/core/assert.hpp"
#include "nprt/raster/framebuffer.hpp"
#include "nprt/raster/interpolate.hpp"
#include "nprt/raster/isa.hpp"
#include "nprt/raster/lanes.hpp"
#include "nprt/raster/lanes_avx2.hpp"
#include "nprt/raster/rasterize.hpp"
#include "nprt/raster/setup.hpp"
#include "nprt/raster/shader.hpp"

#include <emmintrin.h>
#if defined(NPRT_BUILD_AVX2)
#include <immintrin.h>
#endif

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

namespace nprt::raster {
inline namespace NPRT_ISA {

inline constexpr int kTileSize = 64;

/// Per-thread scratch of one tile: who owns each pixel (kNone: no fragment written), and bounds
/// that hold every pixel written (pass 2 scans only those, and resets what it scans).
struct TileVisibility {
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  alignas(32) std::uint32_t owner[kTileSize * kTileSize];
  int minX, minY, maxX, maxY; ///< tile-local bounds of the written pixels; empty when minX > maxX
  TileVisibility() {
    for (std::uint32_t& o : owner) o = kNone;
    reset();
  }
  void reset() { minX = minY = kTileSize, maxX = maxY = -1; }
  /// A primitive that wrote a pixel of the tile, whose bounds in it are [x0, x1) x [y0, y1) (window
  /// pixels): its bounds, not the pixels it wrote, which would cost a minimum and a maximum per row
  /// written in pass 1 for a rectangle about as large (neighbours fill each other's bounds).
  void touchBounds(const Tile& tile, int x0, int x1, int y0, int y1) {
    minX = std::min(minX, x0 - tile.x0), minY = std::min(minY, y0 - tile.y0);
    maxX = std::max(maxX, x1 - 1 - tile.x0), maxY = std::max(maxY, y1 - 1 - tile.y0);
  }
  static TileVisibility& forThisThread() {
    thread_local TileVisibility v;
    return v;
  }
};

/// Multisampling: sample 0's owners of the tile, kept for the other samples' pass 2, where a pixel
/// whose owner is sample 0's takes sample 0's colour rather than being shaded again (a fragment is
/// shaded once, at its pixel's centre, whichever samples it covers: GL 4.6 §14.3.1).
struct SampleReuse {
  alignas(32) std::uint32_t owner[kTileSize * kTileSize]; ///< kNone outside the bounds kept
  int minX = kTileSize, minY = kTileSize, maxX = -1, maxY = -1;
  const Rgba8* colour = nullptr; ///< sample 0's colour buffer
  SampleReuse() {
    for (std::uint32_t& o : owner) o = TileVisibility::kNone;
  }
  /// vis's owners (before pass 2 resets them) kept.
  void keep(const TileVisibility& vis, const Rgba8* sample0) {
    minX = vis.minX, minY = vis.minY, maxX = vis.maxX, maxY = vis.maxY, colour = sample0;
    for (int ly = minY; ly <= maxY; ++ly)
      std::copy_n(vis.owner + ly * kTileSize + minX, maxX - minX + 1, owner + ly * kTileSize + minX);
  }
  /// Back to kNone everywhere, for the next tile.
  void forget() {
    for (int ly = minY; ly <= maxY; ++ly)
      std::fill_n(owner + ly * kTileSize + minX, maxX - minX + 1, TileVisibility::kNone);
    minX = minY = kTileSize, maxX = maxY = -1;
  }
  static SampleReuse& forThisThread() {
    thread_local SampleReuse r;
    return r;
  }
};

/// Per-tile counts of the fragment work (stats.hpp).
struct TileCounts {
  std::uint64_t fragments = 0, depthPassed = 0, shaded = 0;
  bool timed = false; ///< measure the two passes (DrawStats asked for)
  std::uint64_t coverageNs = 0, planesNs = 0, shadingNs = 0;
};

inline std::uint64_t nowNs() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
          .count());
}

namespace detail {

/// Pass 1 of a small primitive into a D24 buffer, written once over the lane type L: W lanes at a
/// time, kRows = W / kCols rows of kCols columns (eight lanes: a row, in column groups, or for
/// bounds at most 4 pixels wide, most of a dense mesh's triangles, two rows of four: half the
/// passes over its rows; one lane: a pixel). The coverage, depth values and tests of
/// resolveByPixel, with the edge functions in int32 (setup.hpp's `small`), and without a branch
/// per pixel where W > 1. Depth per lane: (z0 + dzdx (fx - x0)) + dzdy (fy - y0) in double,
/// clamped to [0, 1] (clampUnit: a NaN and a -0, which std::clamp keeps, give 0, as they round
/// to 0), times 2^24 - 1, rounded to nearest even.
template <class L, int kEdges, int kCols, int N>
void resolveSmallD24(const SetupTriangle<N>& t, std::uint32_t index, const Tile& tile, const DrawState& state,
                     Framebuffer& fb, TileVisibility& vis, TileCounts& counts, int x0, int x1, int y0, int y1) {
  using I = typename L::Int;
  using F = typename L::Float;
  using D = typename L::Double;
  constexpr int kRows = L::kWidth / kCols;
  static_assert(kRows * kCols == L::kWidth && kRows <= 2);
  NPRT_ASSERT(x0 >= tile.x0 && x1 <= tile.x1 && y0 >= tile.y0 && y1 <= tile.y1 && index < TileVisibility::kNone);
  std::uint32_t* depth = fb.pixels().depth;
  const int width = fb.width();
  // Lane l is pixel (dx, dy) = (l mod kCols, l div kCols) of the group.
  const I lane = L::laneIndex(), dx = lane & I(kCols - 1), dy = L::shiftRight(lane, std::countr_zero(unsigned{kCols}));
  I row[kEdges], stepX[kEdges], stepY[kEdges];
  for (int e = 0; e < kEdges; ++e) {
    const Edge& g = t.edgeAt(e);
    const auto sx = static_cast<std::int32_t>(g.stepX), sy = static_cast<std::int32_t>(g.stepY);
    row[e] = I(static_cast<std::int32_t>(g.c + sampleOffset(g, state) + g.stepX * x0 + g.stepY * y0)) +
             (dx * I(sx) + dy * I(sy));
    stepX[e] = I(kCols * sx);
    stepY[e] = I(kRows * sy);
  }
  const bool test = state.depthTest && state.depthFunc != DepthFunc::Always;
  const bool write = state.depthTest && state.depthWrite, lequal = state.depthFunc == DepthFunc::LEqual;
  const D z0(t.z0), dzdx(t.dzdx), dzdy(t.dzdy), tx0(t.x0), ty0(t.y0);
  const F sampleX(state.sampleFx()), sampleY(state.sampleFy());
  const I owner(static_cast<std::int32_t>(index));
  unsigned anyPassed = 0;
  std::uint64_t fragments = 0, passed = 0;
  for (int px = x0; px < x1; px += kCols) {
    // The x term of depth per lane: fx = px + dx + the sample's x (0.5 at the centre), exact in float.
    const D zx = z0 + dzdx * (L::widen(L::toFloat(I(px) + dx) + sampleX) - tx0);
    const auto inCols = I(std::min(kCols, x1 - px)) > dx;
    I E[kEdges];
    for (int e = 0; e < kEdges; ++e) E[e] = row[e];
    for (int py = y0; py < y1; py += kRows) {
      I any = E[0] | E[1] | E[2];
      if constexpr (kEdges == 4) any = any | E[3];
      auto inside = inCols; // and, with two rows, the second row inside the bounds
      if constexpr (kRows == 2) inside = inside && I(y1 - py) > dy;
      const auto cover = L::andNot(any < I(0), inside); // every edge function >= 0, inside
      for (int e = 0; e < kEdges; ++e) E[e] = E[e] + stepY[e];
      // No branch on a group of lanes none of which is covered, or passes the depth test: with
      // every lane masked, the loads and stores below touch nothing, and on a dense mesh which
      // groups are empty follows no pattern (half the triangles face away, behind the other
      // half; small ones cover few of their bounds' pixels), so the branches were mispredicted
      // (measured: coverage some 6% slower with them). The y term: fy = py + dy + the sample's y.
      const D zy = dzdy * (L::widen(L::toFloat(I(py) + dy) + sampleY) - ty0);
      const I zv = L::roundToInt(L::clampUnit(zx + zy) * D(kD24Max));
      // Row r's addresses: its own inside the bounds, else the first row's, its lanes masked off
      // (no address past the last row of the buffers is formed).
      std::uint32_t* d[kRows] = {depth + static_cast<std::size_t>(py) * width + px};
      std::uint32_t* o[kRows] = {vis.owner + (py - tile.y0) * kTileSize + (px - tile.x0)};
      for (int r = 1; r < kRows; ++r) {
        const bool in = py + r < y1;
        d[r] = in ? d[0] + r * width : d[0], o[r] = in ? o[0] + r * kTileSize : o[0];
      }
      auto pass = cover;
      if (test) { // D24 values are below 2^24: signed compares are exact
        const I stored = L::template maskLoadRows<kCols>(d, cover);
        pass = lequal ? L::andNot(zv > stored, pass) : stored > zv && pass;
      }
      const unsigned coverBits = L::bits(cover), passBits = L::bits(pass);
      fragments += static_cast<std::uint64_t>(std::popcount(coverBits));
      passed += static_cast<std::uint64_t>(std::popcount(passBits));
      anyPassed |= passBits;
      if (write) L::template maskStoreRows<kCols>(d, pass, zv);
      L::template maskStoreRows<kCols>(o, pass, owner);
    }
    for (int e = 0; e < kEdges; ++e) row[e] = row[e] + stepX[e];
  }
  counts.fragments += fragments, counts.depthPassed += passed;
  if (anyPassed) vis.touchBounds(tile, x0, x1, y0, y1);
}

/// Pass 1 pixel by pixel in 64 bits (resolveVisibility, below): for a primitive not small, or a D32F buffer.
template <int N> [[gnu::noinline]] void resolveByPixel(const SetupTriangle<N>& t, std::uint32_t index, const Tile& tile,
                                                       const DrawState& state, Framebuffer& fb, TileVisibility& vis,
                                                       TileCounts& counts, int x0, int x1, int y0, int y1) {
  const bool d32f = fb.depthFormat() == DepthFormat::D32F;
  std::uint32_t* depth = fb.pixels().depth;
  const int width = fb.width();

  // Depth is z0 + dzdx (x - x0) + dzdy (y - y0), summed in that order (rasterize.hpp): the x term
  // per column, the y term per row, one addition per pixel.
  double zx[kTileSize];
  const float sampleX = state.sampleFx(), sampleY = state.sampleFy();
  for (int px = x0; px < x1; ++px) zx[px - x0] = t.z0 + t.dzdx * (double(static_cast<float>(px) + sampleX) - t.x0);

  bool wrote = false;
  auto fragment = [&](int px, int py, double zy) {
    ++counts.fragments;
    const std::uint32_t zv = depthValue(d32f, zx[px - x0] + zy);
    const std::size_t i = static_cast<std::size_t>(py) * width + px;
    if (state.depthTest && !depthPasses(state.depthFunc, d32f, zv, depth[i])) return;
    ++counts.depthPassed;
    if (state.depthTest && state.depthWrite) depth[i] = zv;
    NPRT_ASSERT(px >= tile.x0 && px < tile.x1 && py >= tile.y0 && py < tile.y1 && index < TileVisibility::kNone);
    vis.owner[(py - tile.y0) * kTileSize + (px - tile.x0)] = index;
    wrote = true;
  };

  std::int64_t row[4];
  for (int e = 0; e < 4; ++e) {
    const Edge& g = t.edgeAt(e);
    row[e] = g.c + sampleOffset(g, state) + g.stepX * x0 + g.stepY * y0;
  }
  for (int py = y0; py < y1; ++py) {
    const double zy = t.dzdy * (double(static_cast<float>(py) + sampleY) - t.y0);
    std::int64_t E[4] = {row[0], row[1], row[2], row[3]};
    for (int px = x0; px < x1; ++px) {
      if ((E[0] | E[1] | E[2] | E[3]) >= 0) fragment(px, py, zy);
      for (int e = 0; e < 4; ++e) E[e] += t.edgeAt(e).stepX;
    }
    for (int e = 0; e < 4; ++e) row[e] += t.edgeAt(e).stepY;
  }
  if (wrote) vis.touchBounds(tile, x0, x1, y0, y1);
}

/// Pass 1 for one primitive of index `index` in the tile's list: coverage, depth test, depth
/// write, and ownership of the pixels it writes. Inlined into the tile's loop, its paths called:
/// as a function of its own, its prologue and epilogue (the per-pixel path's stack frame) were
/// paid by every primitive (measured: coverage 7-9% slower on the horse).
template <int N> [[gnu::always_inline]] inline void resolveVisibility(const SetupTriangle<N>& t, std::uint32_t index,
                                                                      const Tile& tile, const DrawState& state,
                                                                      Framebuffer& fb, TileVisibility& vis,
                                                                      TileCounts& counts) {
  const int x0 = std::max(t.minX, tile.x0), x1 = std::min(t.maxX + 1, tile.x1);
  const int y0 = std::max(t.minY, tile.y0), y1 = std::min(t.maxY + 1, tile.y1);
  if (x0 >= x1 || y0 >= y1) return;
  if (t.small && fb.depthFormat() != DepthFormat::D32F) {
    using L = WidestLanes;
    constexpr int W = L::kWidth;
    if (t.line) return resolveSmallD24<L, 4, W>(t, index, tile, state, fb, vis, counts, x0, x1, y0, y1);
    if constexpr (W == 8)
      if (x1 - x0 <= 4) return resolveSmallD24<L, 3, 4>(t, index, tile, state, fb, vis, counts, x0, x1, y0, y1);
    return resolveSmallD24<L, 3, W>(t, index, tile, state, fb, vis, counts, x0, x1, y0, y1);
  }
  resolveByPixel(t, index, tile, state, fb, vis, counts, x0, x1, y0, y1);
}

} // namespace detail

/// Per-thread planes of a tile's deferred primitives (setup.hpp): entry k, for the tile's
/// primitive k, is made while stamp[k] is not the tile's stamp, then is valid for the tile.
template <int N> struct DeferredPlanes {
  std::vector<VaryingPlanes<N>> planes;
  std::vector<std::uint32_t> stamp;
  std::vector<std::uint32_t> needed; ///< the tile's primitives that own a pixel (a count says how many)
  /// made[k] == current: entry k's planes are made for this tile (a multisampled draw's later
  /// samples need most of them again).
  std::vector<std::uint32_t> made;
  std::uint32_t current = 0;
  void startTile(std::size_t primitives) {
    if (planes.size() < primitives) planes.resize(primitives);
    if (needed.size() < primitives) needed.resize(primitives);
    if (stamp.size() < primitives + 1) stamp.resize(primitives + 1, current); // + 1: the spare entry
    if (made.size() < primitives) made.resize(primitives, current);
    if (++current == 0) { // wrapped: every entry stale
      std::fill(stamp.begin(), stamp.end(), current);
      std::fill(made.begin(), made.end(), current++);
    }
  }
  static DeferredPlanes& forThisThread() {
    thread_local DeferredPlanes p;
    return p;
  }
};

namespace detail {

/// Pass 1 of the tile: its primitives in order (resolveVisibility).
template <int N> void resolveTile(std::span<const SetupTriangle<N>* const> prims, const Tile& tile,
                                  const DrawState& state, Framebuffer& fb, TileVisibility& vis, TileCounts& counts) {
  vis.reset();
  for (std::size_t k = 0; k < prims.size(); ++k) {
    if (k + 6 < prims.size()) {
      prefetchLine(prims[k + 6]);
      prefetchLine(reinterpret_cast<const char*>(prims[k + 6]) + 64);
    }
    resolveVisibility(*prims[k], static_cast<std::uint32_t>(k), tile, state, fb, vis, counts);
  }
}

/// The planes of the deferred primitives that own a pixel, before pass 2: listed in one scan of the
/// owners, then made in a row with the vertices a few primitives ahead prefetched (in tile order
/// they are scattered over the mesh; made on demand in pass 2, each waited for its cache misses).
template <int N, class VertexSource> void makeDeferredPlanes(std::span<const SetupTriangle<N>* const> prims,
                                                             const TileVisibility& vis, const VertexSource& source,
                                                             DeferredPlanes<N>& deferred) {
  // Owners marked without a branch (a pixel no one wrote marks the spare entry at the end), then
  // listed in submission order, in which neighbouring triangles share vertices, again without a
  // branch (whether a primitive owns a pixel follows no pattern: a mispredicted branch each).
  std::uint32_t* const needed = deferred.needed.data();
  std::size_t neededCount = 0;
  const auto spare = static_cast<std::uint32_t>(prims.size());
  std::uint32_t* const stamp = deferred.stamp.data();
  const std::uint32_t current = deferred.current;
  for (int ly = vis.minY; ly <= vis.maxY; ++ly)
    for (int lx = vis.minX; lx <= vis.maxX; ++lx) stamp[std::min(vis.owner[ly * kTileSize + lx], spare)] = current;
  for (std::uint32_t k = 0; k < spare; ++k) {
    needed[neededCount] = k;
    neededCount += stamp[k] == current;
  }
  // Two stages ahead: the record's vertex ids (a line pass 1 never read), then the vertices.
  // Those that setup made the planes of (not deferred: clipped, rare) are passed over.
  constexpr std::size_t kAhead = 6;
  for (std::size_t j = 0; j < neededCount; ++j) {
    if (j + 2 * kAhead < neededCount) prefetchLine(prims[needed[j + 2 * kAhead]]->vertex);
    if (j + kAhead < neededCount)
      if (const SetupTriangle<N>& a = *prims[needed[j + kAhead]]; a.deferred) source.prefetch(a);
    const std::uint32_t k = needed[j];
    if (!prims[k]->deferred || deferred.made[k] == current) continue;
    deferred.made[k] = current;
    float scratch[3][N > 0 ? N : 1];
    const float* v[3];
    for (int i = 0; i < 3; ++i) v[i] = source.get(*prims[k], i, scratch[i]);
    deferred.planes[k].set(v[0], v[1], v[2]);
  }
}

/// The tile's written pixels, row by row within vis's bounds, their owners reset to kNone as they
/// are read, given to take(owner, pixel, n) Q at a time (the last ones fewer): owner[l] the index
/// of the primitive that owns pixel l, pixel[l] its place ly * 64 + lx in the tile. The owners are
/// read W = L::kWidth at a time, the written ones compressed onto the end of the list, with no
/// branch per pixel. Bounds rounded out to groups of W read only unwritten owners (pass 1 writes
/// only inside the bounds, and earlier tiles reset what they scanned).
template <class L, int Q, class Take> [[gnu::always_inline]] inline void listWritten(TileVisibility& vis, Take take) {
  using I = typename L::Int;
  constexpr int W = L::kWidth;
  constexpr auto kAll = static_cast<unsigned>((1u << W) - 1u);
  static_assert(static_cast<std::int32_t>(TileVisibility::kNone) == -1);
  alignas(32) std::int32_t owner[Q + 2 * W], pixel[Q + 2 * W];
  int listed = 0;
  const I none(-1), column = L::laneIndex();
  for (int ly = vis.minY; ly <= vis.maxY; ++ly) {
    auto* const owners = reinterpret_cast<std::int32_t*>(vis.owner + ly * kTileSize);
    for (int lx = vis.minX & ~(W - 1); lx <= vis.maxX; lx += W) {
      const I k = L::loadInt(owners + lx);
      const unsigned written = ~L::bits(k == none) & kAll;
      if (!written) continue;
      L::storeInt(owners + lx, none);
      L::storeInt(owner + listed, L::compress(k, written));
      L::storeInt(pixel + listed, L::compress(I(ly * kTileSize + lx) + column, written));
      listed += std::popcount(written);
      while (listed >= Q) {
        take(owner, pixel, Q);
        listed -= Q;
        L::storeInt(owner, L::loadInt(owner + Q)), L::storeInt(pixel, L::loadInt(pixel + Q));
      }
    }
  }
  if (listed > 0) take(owner, pixel, listed);
}

/// Pass 2 with colour writes off (a depth or primitive-id pass): the written pixels' primitive
/// ids, W owners at a time, gathered from the tile's primitives' ids listed first, with no branch
/// per pixel; the owners reset as listWritten resets them.
template <class L, int N> void writePrimitiveIds(std::span<const SetupTriangle<N>* const> prims, const Tile& tile,
                                                 Framebuffer& fb, TileVisibility& vis) {
  using I = typename L::Int;
  constexpr int W = L::kWidth;
  std::uint32_t* prim = fb.pixels().primitiveId;
  thread_local std::vector<std::int32_t> ids;
  if (prim) {
    if (ids.size() < prims.size()) ids.resize(prims.size());
    for (std::size_t k = 0; k < prims.size(); ++k) ids[k] = static_cast<std::int32_t>(prims[k]->primitiveId);
  }
  const int width = fb.width();
  const I none(-1);
  for (int ly = vis.minY; ly <= vis.maxY; ++ly) {
    auto* const owners = reinterpret_cast<std::int32_t*>(vis.owner + ly * kTileSize);
    for (int lx = vis.minX & ~(W - 1); lx <= vis.maxX; lx += W) { // groups of W inside the tile's 64 columns
      const I k = L::loadInt(owners + lx);
      L::storeInt(owners + lx, none);
      if (!prim) continue;
      // Written lanes: those with an owner (never one past the tile's edge, where pass 1 writes nothing).
      const auto written = !(k == none);
      std::uint32_t* const row[1] = {prim + static_cast<std::size_t>(tile.y0 + ly) * width + tile.x0 + lx};
      L::template maskStoreRows<W>(row, written, L::maskGather(ids.data(), k, written));
    }
  }
}

/// Pass 2's lanes: groups of up to Q = shaderLanes<Shader>() written pixels of a tile, each
/// interpolated in its owner's planes (a deferred primitive's made by makeDeferredPlanes), shaded
/// together, their colours and primitive ids written.
template <class Shader> class WrittenLanes {
  static constexpr int N = Shader::kVaryings;
  static constexpr int Q = shaderLanes<Shader>();
  static constexpr bool kInterpolate = readsVaryings<Shader>(); // shader.hpp
  // Eight lanes interpolated together (interpolate8) where the AVX2 build has eight lanes and
  // varyings; lane by lane (interpolateLane) otherwise (without varyings, the optimiser drops what
  // the shader does not read, which leaves little).
#if defined(NPRT_BUILD_AVX2)
  static constexpr bool kWide = Q == 8 && kInterpolate;
#else
  static constexpr bool kWide = false;
#endif

public:
  static constexpr int kLanes = Q;
  WrittenLanes(std::span<const SetupTriangle<N>* const> prims, const Tile& tile, const Shader& shader, Framebuffer& fb,
               const DeferredPlanes<N>& deferred, TileCounts& counts)
      : prims_(prims), tile_(tile), shader_(shader), colour_(fb.pixels().colour), prim_(fb.pixels().primitiveId),
        width_(fb.width()), deferred_(deferred), counts_(counts) {
    if constexpr (shaderDerivatives<Shader>()) // the derivatives not formed read as 0
      for (int k = 0; k < derivativesFrom<Shader>(); ++k)
        for (int l = 0; l < Q; ++l) q_.dVdx[k][l] = q_.dVdy[k][l] = 0.0F;
    if constexpr (!kInterpolate)
      for (int k = 0; k < N; ++k)
        for (int l = 0; l < Q; ++l) q_.varying[k][l] = 0.0F; // never read
  }

  /// The list's first n (<= Q) pixels, owner[l] the index in `prims` of pixel[l]'s (its offset in
  /// the tile), into lanes 0 .. n - 1, then shaded.
  void shade(const std::int32_t* owner, const std::int32_t* pixel, int n) {
    // Unrolled lane by lane (n = 8 is the common call; rolled, the flat pass ran 6% slower),
    // rolled for kWide (unrolled, three-tone's pass 2 ran a tenth slower).
    if constexpr (kWide) {
#pragma GCC unroll 1
      for (int l = 0; l < n; ++l) take(owner, pixel, l);
    } else {
      NPRT_ASSERT(n <= Q);
      if (n > Q) __builtin_unreachable();
#pragma GCC unroll 8
      for (int l = 0; l < n; ++l) take(owner, pixel, l);
    }
    flush(n);
  }

private:
  void take(const std::int32_t* owner, const std::int32_t* pixel, int l) {
    const auto k = static_cast<std::uint32_t>(owner[l]);
    const auto at64 = static_cast<std::uint32_t>(pixel[l]); // unsigned: % and / are a mask and a shift
    const int px = tile_.x0 + static_cast<int>(at64 % kTileSize), py = tile_.y0 + static_cast<int>(at64 / kTileSize);
    NPRT_ASSERT(k < prims_.size() && px >= tile_.x0 && px < tile_.x1 && py >= tile_.y0 && py < tile_.y1);
    const SetupTriangle<N>& t = *prims_[k];
    at_[l] = static_cast<std::size_t>(py) * width_ + px;
    if (prim_) prim_[at_[l]] = t.primitiveId;
    const VaryingPlanes<N>& planes = t.deferred ? deferred_.planes[k] : t.planes();
    if constexpr (kWide)
      laneTriangle_[l] = &t, lanePlanes_[l] = &planes, laneX_[l] = px, laneY_[l] = py;
    else
      interpolateLane<shaderDerivatives<Shader>(), derivativesFrom<Shader>(), kInterpolate>(t, planes, px, py, q_, l);
  }

  void flush(int lanes) {
#if defined(NPRT_BUILD_AVX2)
    if constexpr (kWide) {
      for (int l = lanes; l < 8; ++l) // unused lanes repeat lane 0
        laneTriangle_[l] = laneTriangle_[0], lanePlanes_[l] = lanePlanes_[0], laneX_[l] = laneX_[0],
        laneY_[l] = laneY_[0];
      interpolate8<shaderDerivatives<Shader>(), derivativesFrom<Shader>(), kInterpolate>(laneTriangle_, lanePlanes_,
                                                                                         laneX_, laneY_, q_);
    }
#endif
    // Unused lanes repeat lane 0, so the shader sees only real fragments.
    for (int l = kWide ? Q : lanes; l < Q; ++l) {
      for (int k = 0; k < N; ++k) q_.varying[k][l] = q_.varying[k][0];
      if constexpr (shaderDerivatives<Shader>())
        for (int k = derivativesFrom<Shader>(); k < N; ++k)
          q_.dVdx[k][l] = q_.dVdx[k][0], q_.dVdy[k][l] = q_.dVdy[k][0];
      q_.fragCoordX[l] = q_.fragCoordX[0], q_.fragCoordY[l] = q_.fragCoordY[0], q_.fragDepth[l] = q_.fragDepth[0];
      q_.primitiveId[l] = q_.primitiveId[0], q_.frontFacing[l] = q_.frontFacing[0];
    }
    q_.coverage = static_cast<std::uint8_t>((1u << lanes) - 1u);
    if constexpr (Q == 8) {
      Rgba8 out[8];
      shader_.fragment8(q_, out);
      for (int l = 0; l < lanes; ++l) colour_[at_[l]] = out[l];
    } else {
      glm::vec4 out[4];
      (void)shader_.fragment(q_, out);
      for (int l = 0; l < lanes; ++l)
        colour_[at_[l]] = {toUnorm8(out[l].r), toUnorm8(out[l].g), toUnorm8(out[l].b), toUnorm8(out[l].a)};
    }
    counts_.shaded += static_cast<std::uint64_t>(lanes);
  }

  std::span<const SetupTriangle<N>* const> prims_;
  const Tile& tile_;
  const Shader& shader_;
  Rgba8* colour_;
  std::uint32_t* prim_;
  int width_;
  const DeferredPlanes<N>& deferred_;
  TileCounts& counts_;
  FragmentLanes<N, Q> q_;
  std::size_t at_[Q];
  const SetupTriangle<N>* laneTriangle_[8];
  const VaryingPlanes<N>* lanePlanes_[8];
  int laneX_[8], laneY_[8];
};

/// Pass 2 with colour writes on: the written pixels (listWritten) shaded by WrittenLanes; with
/// `reuse` (a multisampled draw's samples after the first), a pixel whose owner is sample 0's
/// takes sample 0's colour.
template <class Shader> void shadeWritten(std::span<const SetupTriangle<Shader::kVaryings>* const> prims,
                                          const Tile& tile, const Shader& shader, Framebuffer& fb, TileVisibility& vis,
                                          const DeferredPlanes<Shader::kVaryings>& deferred, TileCounts& counts,
                                          const SampleReuse* reuse) {
  WrittenLanes<Shader> lanes(prims, tile, shader, fb, deferred, counts);
  constexpr int Q = WrittenLanes<Shader>::kLanes;
  auto take = [&](const std::int32_t* owner, const std::int32_t* pixel, int n) { lanes.shade(owner, pixel, n); };
  if (!reuse) return listWritten<WidestLanes, Q>(vis, take);
  // Pixels sample 0 shaded for the same primitive take its colour; the others are gathered into
  // full groups of Q before they are shaded (a group shaded for a few lanes costs a whole one).
  Rgba8* colour = fb.pixels().colour;
  std::uint32_t* prim = fb.pixels().primitiveId;
  const int width = fb.width();
  alignas(32) std::int32_t keptOwner[2 * Q], keptPixel[2 * Q];
  int kept = 0;
  listWritten<WidestLanes, Q>(vis, [&](const std::int32_t* owner, const std::int32_t* pixel, int n) {
    for (int l = 0; l < n; ++l) {
      const auto at64 = static_cast<std::uint32_t>(pixel[l]);
      if (reuse->owner[at64] != static_cast<std::uint32_t>(owner[l])) {
        keptOwner[kept] = owner[l], keptPixel[kept] = pixel[l], ++kept;
        continue;
      }
      const std::size_t at = static_cast<std::size_t>(tile.y0 + static_cast<int>(at64 / kTileSize)) * width +
                             static_cast<std::size_t>(tile.x0 + static_cast<int>(at64 % kTileSize));
      colour[at] = reuse->colour[at];
      if (prim) prim[at] = prims[static_cast<std::size_t>(owner[l])]->primitiveId;
    }
    if (kept >= Q) {
      take(keptOwner, keptPixel, Q);
      kept -= Q;
      std::copy_n(keptOwner + Q, kept, keptOwner), std::copy_n(keptPixel + Q, kept, keptPixel);
    }
  });
  if (kept > 0) take(keptOwner, keptPixel, kept);
}

} // namespace detail

/// Rasterizes the primitives of one tile, in order, through the visibility buffer (see above).
/// Requires shadesVisibleOnly<Shader>() and no blending. `source` gives the varyings of a deferred
/// primitive's vertices for its planes (get(primitive, k, float* scratch) -> const float*, and
/// prefetch(primitive) ahead of it): only those that own a pixel are ever made (most of a dense
/// mesh's triangles are hidden or cover no pixel centre).
/// Multisampled (`reuse` set), sample 0's owners are kept in it before its pass 2, and the other
/// samples' pass 2 takes sample 0's colour where the owner is the same (SampleReuse).
template <class Shader, class VertexSource>
void rasterizeTileVisible(std::span<const SetupTriangle<Shader::kVaryings>* const> prims, const Tile& tile,
                          const DrawState& state, const Shader& shader, Framebuffer& fb, TileCounts& counts,
                          const VertexSource& source, SampleReuse* reuse = nullptr, int sample = 0) {
  constexpr int N = Shader::kVaryings;
  static_assert(shadesVisibleOnly<Shader>());
  TileVisibility& vis = TileVisibility::forThisThread();
  const std::uint64_t t0 = counts.timed ? nowNs() : 0;
  detail::resolveTile(prims, tile, state, fb, vis, counts);
  const std::uint64_t t1 = counts.timed ? nowNs() : 0;
  counts.coverageNs += t1 - t0;
  if (reuse && sample == 0) reuse->keep(vis, fb.pixels().colour);
  if (vis.maxX < 0) return;
  if (!state.colourWrite) {
    detail::writePrimitiveIds<WidestLanes>(prims, tile, fb, vis);
    if (counts.timed) counts.shadingNs += nowNs() - t1;
    return;
  }
  DeferredPlanes<N>& deferred = DeferredPlanes<N>::forThisThread();
  if (sample == 0) deferred.startTile(prims.size()); // once a tile: later samples reuse the planes made
  if constexpr (readsVaryings<Shader>()) detail::makeDeferredPlanes(prims, vis, source, deferred);
  const std::uint64_t t2 = counts.timed ? nowNs() : 0;
  counts.planesNs += t2 - t1;
  detail::shadeWritten(prims, tile, shader, fb, vis, deferred, counts, reuse && sample > 0 ? reuse : nullptr);
  if (counts.timed) counts.shadingNs += nowNs() - t2;
}

} // namespace NPRT_ISA
} // namespace nprt::raster
