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
// (interpolate8: the same operations, lane for lane); with colour writes off it only writes
// primitive ids, eight pixels at a time in the AVX2 build (writePrimitiveIds).

#include "nprt/raster/framebuffer.hpp"
#include "nprt/raster/isa.hpp"
#include "nprt/raster/lanes_avx2.hpp"
#include "nprt/raster/rasterize.hpp"
#include "nprt/raster/setup.hpp"
#include "nprt/raster/shader.hpp"

#include <emmintrin.h>
#if defined(NPRT_BUILD_AVX2)
#include <immintrin.h>
#endif

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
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

#if defined(NPRT_BUILD_AVX2)
/// Pass 1 of a small primitive into a D24 buffer, eight pixels at a time: the same coverage,
/// depth values and tests as the scalar path below, without a branch per pixel. The eight lanes
/// are kCols columns of 8 / kCols rows (8: a row, in column groups; 4: two rows, for bounds at
/// most 4 pixels wide, most of a dense mesh's triangles: half the passes over its rows).
/// Depth per lane: (z0 + dzdx (fx - x0)) + dzdy (fy - y0) in double, clamped to [0, 1] as
/// std::clamp does, times 2^24 - 1, rounded to nearest even (cvtpd2dq, as cvtsd2si); NaN -> 0.
template <int kEdges, int kCols, int N>
void resolveSmallD24(const SetupTriangle<N>& t, std::uint32_t index, const Tile& tile, const DrawState& state,
                     Framebuffer& fb, TileVisibility& vis, TileCounts& counts, int x0, int x1, int y0, int y1) {
  static_assert(kCols == 8 || kCols == 4);
  constexpr int kRows = 8 / kCols;
  std::uint32_t* depth = fb.pixels().depth;
  const int width = fb.width();
  constexpr int edges = kEdges; // a template parameter, so that the edge registers stay registers
  // Lane l is pixel (dx, dy) = (l mod kCols, l div kCols) of the group.
  const __m256i dx = kCols == 8 ? _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7) : _mm256_setr_epi32(0, 1, 2, 3, 0, 1, 2, 3);
  const __m256i dy = kCols == 8 ? _mm256_setzero_si256() : _mm256_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1);
  __m256i row[4], stepX[4], stepY[4];
  for (int e = 0; e < edges; ++e) {
    const Edge& g = t.edgeAt(e);
    const auto sx = static_cast<std::int32_t>(g.stepX), sy = static_cast<std::int32_t>(g.stepY);
    row[e] = _mm256_add_epi32(
        _mm256_set1_epi32(static_cast<std::int32_t>(g.c + g.stepX * x0 + g.stepY * y0)),
        _mm256_add_epi32(_mm256_mullo_epi32(dx, _mm256_set1_epi32(sx)), _mm256_mullo_epi32(dy, _mm256_set1_epi32(sy))));
    stepX[e] = _mm256_set1_epi32(kCols * sx);
    stepY[e] = _mm256_set1_epi32(kRows * sy);
  }
  const bool test = state.depthTest, write = state.depthTest && state.depthWrite;
  const bool lequal = state.depthFunc == DepthFunc::LEqual, always = state.depthFunc == DepthFunc::Always;
  const __m256d z0 = _mm256_set1_pd(t.z0), dzdx = _mm256_set1_pd(t.dzdx), dzdy = _mm256_set1_pd(t.dzdy);
  const __m256d tx0 = _mm256_set1_pd(t.x0), ty0 = _mm256_set1_pd(t.y0);
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0), scale = _mm256_set1_pd(kD24Max);
  const __m256 half = _mm256_set1_ps(0.5F);
  const std::uint32_t indexBits = index;
  int anyPassed = 0;
  std::uint64_t fragments = 0, passed = 0;
  for (int px = x0; px < x1; px += kCols) {
    // The x term of depth per lane: fx = px + dx + 0.5 exactly in float.
    const __m256 fx = _mm256_add_ps(_mm256_cvtepi32_ps(_mm256_add_epi32(_mm256_set1_epi32(px), dx)), half);
    const __m256d zxLo =
        _mm256_add_pd(z0, _mm256_mul_pd(dzdx, _mm256_sub_pd(_mm256_cvtps_pd(_mm256_castps256_ps128(fx)), tx0)));
    const __m256d zxHi =
        _mm256_add_pd(z0, _mm256_mul_pd(dzdx, _mm256_sub_pd(_mm256_cvtps_pd(_mm256_extractf128_ps(fx, 1)), tx0)));
    const __m256i inCols = _mm256_cmpgt_epi32(_mm256_set1_epi32(std::min(kCols, x1 - px)), dx);
    __m256i E[4];
    for (int e = 0; e < edges; ++e) E[e] = row[e];
    for (int py = y0; py < y1; py += kRows) {
      __m256i any = _mm256_or_si256(_mm256_or_si256(E[0], E[1]), E[2]);
      if constexpr (edges == 4) any = _mm256_or_si256(any, E[3]);
      __m256i inside = inCols; // and, with two rows, the second row inside the bounds
      if constexpr (kRows == 2) inside = _mm256_and_si256(inside, _mm256_cmpgt_epi32(_mm256_set1_epi32(y1 - py), dy));
      const __m256i cover = _mm256_andnot_si256(_mm256_srai_epi32(any, 31), inside); // all >= 0, inside
      for (int e = 0; e < edges; ++e) E[e] = _mm256_add_epi32(E[e], stepY[e]);
      const int coverBits = _mm256_movemask_ps(_mm256_castsi256_ps(cover));
      // No branch on a group of lanes none of which is covered, or passes the depth test: with
      // every lane masked, the loads and stores below touch nothing, and on a dense mesh which
      // groups are empty follows no pattern (half the triangles face away, behind the other
      // half; small ones cover few of their bounds' pixels), so the branches were mispredicted
      // (measured: coverage some 6% slower with them).
      // The y term per lane: fy = py + dy + 0.5 exactly in float.
      const __m256 fy = _mm256_add_ps(_mm256_cvtepi32_ps(_mm256_add_epi32(_mm256_set1_epi32(py), dy)), half);
      const __m256d zyLo = _mm256_mul_pd(dzdy, _mm256_sub_pd(_mm256_cvtps_pd(_mm256_castps256_ps128(fy)), ty0));
      const __m256d zyHi = _mm256_mul_pd(dzdy, _mm256_sub_pd(_mm256_cvtps_pd(_mm256_extractf128_ps(fy, 1)), ty0));
      // max(z, 0) is 0 for a NaN (maxpd returns its second operand when unordered), then min(., 1):
      // the integers of the scalar path (std::clamp keeps a NaN and a -0, which round to 0 too).
      auto d24 = [&](__m256d zx, __m256d zy) {
        const __m256d z = _mm256_min_pd(_mm256_max_pd(_mm256_add_pd(zx, zy), zero), one);
        return _mm256_cvtpd_epi32(_mm256_mul_pd(z, scale));
      };
      const __m256i zv = kCols == 8 ? _mm256_set_m128i(d24(zxHi, zyHi), d24(zxLo, zyLo))
                                    : _mm256_set_m128i(d24(zxLo, zyHi), d24(zxLo, zyLo));
      std::uint32_t* d = depth + static_cast<std::size_t>(py) * width + px;
      std::uint32_t* o = vis.owner + (py - tile.y0) * kTileSize + (px - tile.x0);
      // The second row's addresses (two rows): its own inside the bounds, else the first row's,
      // its lanes masked off (no address past the last row of the buffers is formed).
      const bool second = kRows == 2 && py + 1 < y1;
      std::uint32_t* d2 = second ? d + width : d;
      std::uint32_t* o2 = second ? o + kTileSize : o;
      __m256i pass = cover;
      if (test && !always) {
        __m256i stored;
        if constexpr (kCols == 8) {
          stored = _mm256_maskload_epi32(reinterpret_cast<const int*>(d), cover);
        } else {
          stored = _mm256_set_m128i(_mm_maskload_epi32(reinterpret_cast<const int*>(d2), half4i(cover, 1)),
                                    _mm_maskload_epi32(reinterpret_cast<const int*>(d), half4i(cover, 0)));
        }
        // D24 values are below 2^24: signed compares are exact.
        const __m256i ok = lequal ? _mm256_andnot_si256(_mm256_cmpgt_epi32(zv, stored), _mm256_set1_epi32(-1))
                                  : _mm256_cmpgt_epi32(stored, zv);
        pass = _mm256_and_si256(pass, ok);
      }
      const int passBits = _mm256_movemask_ps(_mm256_castsi256_ps(pass));
      fragments += static_cast<std::uint64_t>(__builtin_popcount(static_cast<unsigned>(coverBits)));
      passed += static_cast<std::uint64_t>(__builtin_popcount(static_cast<unsigned>(passBits)));
      anyPassed |= passBits;
      const __m256i ownerBits = _mm256_set1_epi32(static_cast<int>(indexBits));
      if constexpr (kCols == 8) {
        if (write) _mm256_maskstore_epi32(reinterpret_cast<int*>(d), pass, zv);
        _mm256_maskstore_epi32(reinterpret_cast<int*>(o), pass, ownerBits);
      } else {
        if (write) {
          _mm_maskstore_epi32(reinterpret_cast<int*>(d), half4i(pass, 0), half4i(zv, 0));
          _mm_maskstore_epi32(reinterpret_cast<int*>(d2), half4i(pass, 1), half4i(zv, 1));
        }
        _mm_maskstore_epi32(reinterpret_cast<int*>(o), half4i(pass, 0), half4i(ownerBits, 0));
        _mm_maskstore_epi32(reinterpret_cast<int*>(o2), half4i(pass, 1), half4i(ownerBits, 1));
      }
    }
    for (int e = 0; e < edges; ++e) row[e] = _mm256_add_epi32(row[e], stepX[e]);
  }
  counts.fragments += fragments, counts.depthPassed += passed;
  if (anyPassed) vis.touchBounds(tile, x0, x1, y0, y1);
}
#endif

/// Pass 1 pixel by pixel (resolveVisibility, below): for a primitive with no eight-lane path.
template <int N> [[gnu::noinline]] void resolveByPixel(const SetupTriangle<N>& t, std::uint32_t index, const Tile& tile,
                                                       const DrawState& state, Framebuffer& fb, TileVisibility& vis,
                                                       TileCounts& counts, int x0, int x1, int y0, int y1) {
  const bool d32f = fb.depthFormat() == DepthFormat::D32F;
  std::uint32_t* depth = fb.pixels().depth;
  const int width = fb.width();

  // Depth is z0 + dzdx (x - x0) + dzdy (y - y0), summed in that order (rasterize.hpp): the x term
  // per column, the y term per row, one addition per pixel.
  double zx[kTileSize];
  for (int px = x0; px < x1; ++px) zx[px - x0] = t.z0 + t.dzdx * (double(static_cast<float>(px) + 0.5F) - t.x0);

  bool wrote = false;
  auto fragment = [&](int px, int py, double zy) {
    ++counts.fragments;
    const std::uint32_t zv = depthValue(d32f, zx[px - x0] + zy);
    const std::size_t i = static_cast<std::size_t>(py) * width + px;
    if (state.depthTest && !depthPasses(state.depthFunc, d32f, zv, depth[i])) return;
    ++counts.depthPassed;
    if (state.depthTest && state.depthWrite) depth[i] = zv;
    vis.owner[(py - tile.y0) * kTileSize + (px - tile.x0)] = index;
    wrote = true;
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
    if (wrote) vis.touchBounds(tile, x0, x1, y0, y1);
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
#if defined(NPRT_BUILD_AVX2)
  if (t.small && fb.depthFormat() != DepthFormat::D32F) {
    if (t.line) return resolveSmallD24<4, 8>(t, index, tile, state, fb, vis, counts, x0, x1, y0, y1);
    if (x1 - x0 <= 4) return resolveSmallD24<3, 4>(t, index, tile, state, fb, vis, counts, x0, x1, y0, y1);
    return resolveSmallD24<3, 8>(t, index, tile, state, fb, vis, counts, x0, x1, y0, y1);
  }
#endif
  resolveByPixel(t, index, tile, state, fb, vis, counts, x0, x1, y0, y1);
}

/// The perspective-correct weights (w1, w2) of primitive t at pixel (px, py), as rasterize.hpp
/// computes them for a quad lane (helper lanes included).
template <int N> glm::vec2 pixelWeights(const SetupTriangle<N>& t, int px, int py) {
  const float fx = static_cast<float>(px) + 0.5F, fy = static_cast<float>(py) + 0.5F;
  const float dx = fx - t.x0, dy = fy - t.y0;
  const float l1 = t.b1x * dx + t.b1y * dy, l2 = t.b2x * dx + t.b2y * dy;
  const float l0 = 1.0F - l1 - l2;
  const float p0 = l0 * t.invW[0], p1 = l1 * t.invW[1], p2 = l2 * t.invW[2];
  const float inv = 1.0F / (p0 + p1 + p2);
  return {p1 * inv, p2 * inv};
}

/// One lane of pass 2: the built-ins and (kVaryings) the interpolants of primitive t at pixel
/// (px, py), as rasterize.hpp computes them for a quad lane; for a shader with derivatives, also those at the pixel's
/// quad neighbours in x and in y, and their differences (shader.hpp).
template <bool kDerivatives, int kFrom, bool kVaryings, int N, int L>
void interpolateLane(const SetupTriangle<N>& t, const VaryingPlanes<N>& v, int px, int py, FragmentLanes<N, L>& q,
                     int lane) {
  const float fx = static_cast<float>(px) + 0.5F, fy = static_cast<float>(py) + 0.5F;
  q.fragCoordX[lane] = fx;
  q.fragCoordY[lane] = fy;
  q.fragDepth[lane] = static_cast<float>(t.z0 + t.dzdx * (double(fx) - t.x0) + t.dzdy * (double(fy) - t.y0));
  q.primitiveId[lane] = t.primitiveId;
  q.frontFacing[lane] = t.frontFacing;
  if constexpr (!kVaryings) return; // the shader reads none (shader.hpp, readsVaryings)
  const glm::vec2 w = pixelWeights(t, px, py);
  for (int k = 0; k < N; ++k) q.varying[k][lane] = v.v0[k] + w[0] * v.d1[k] + w[1] * v.d2[k];
  if constexpr (kDerivatives) {
    const glm::vec2 wx = pixelWeights(t, px ^ 1, py), wy = pixelWeights(t, px, py ^ 1);
    const bool left = (px & 1) == 0, top = (py & 1) == 0;
    for (int k = kFrom; k < N; ++k) {
      const float here = q.varying[k][lane];
      const float vx = v.v0[k] + wx[0] * v.d1[k] + wx[1] * v.d2[k];
      const float vy = v.v0[k] + wy[0] * v.d1[k] + wy[1] * v.d2[k];
      q.dVdx[k][lane] = left ? vx - here : here - vx;
      q.dVdy[k][lane] = top ? vy - here : here - vy;
    }
  }
}

#if defined(NPRT_BUILD_AVX2)
/// Pass 2's interpolation of eight lanes at once: what interpolateLane<false, 0, kVaryings> gives
/// each lane l (primitive t[l] with planes v[l] at pixel (px[l], py[l])), by the same IEEE
/// operations in the same order, eight lanes wide (depth, weights) or a lane's varyings wide (the
/// planes, up to eight varyings a vector, then transposed into q's [varying][lane] order). The
/// records' fields come in by rows, two loads a lane, transposed.
/// Kept out of line: inlined into the tile function, it ran slower (three-tone's pass 2 by a quarter).
template <bool kVaryings, int N>
[[gnu::noinline]] void interpolate8(const SetupTriangle<N>* const (&t)[8], const VaryingPlanes<N>* const (&v)[8],
                                    const int (&px)[8], const int (&py)[8], FragmentLanes<N, 8>& q) {
  using S = SetupTriangle<N>; // the rows read: z0, dzdx, dzdy, (x0, y0); b1x, b1y, b2x, b2y, invW[3]
  static_assert(offsetof(S, dzdx) == offsetof(S, z0) + 8 && offsetof(S, dzdy) == offsetof(S, z0) + 16 &&
                offsetof(S, x0) == offsetof(S, z0) + 24 && offsetof(S, y0) == offsetof(S, z0) + 28);
  static_assert(offsetof(S, b1y) == offsetof(S, b1x) + 4 && offsetof(S, b2x) == offsetof(S, b1x) + 8 &&
                offsetof(S, b2y) == offsetof(S, b1x) + 12 && offsetof(S, invW) == offsetof(S, b1x) + 16 &&
                offsetof(S, b1x) + 32 <= sizeof(S));
  const __m256 half = _mm256_set1_ps(0.5F);
  const __m256 fx = _mm256_add_ps(_mm256_cvtepi32_ps(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(px))), half);
  const __m256 fy = _mm256_add_ps(_mm256_cvtepi32_ps(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(py))), half);
  _mm256_store_ps(q.fragCoordX, fx);
  _mm256_store_ps(q.fragCoordY, fy);
  __m256d depth[2][4]; // per four lanes: z0, dzdx, dzdy, (x0, y0)
  for (int h = 0; h < 2; ++h) {
    for (int l = 0; l < 4; ++l) depth[h][l] = _mm256_loadu_pd(&t[4 * h + l]->z0);
    transpose4(depth[h]);
  }
  __m256 x0, y0; // from the (x0, y0) pairs of lanes 0-3 and 4-7
  splitPairs(_mm256_castpd_ps(depth[0][3]), _mm256_castpd_ps(depth[1][3]), x0, y0);
  for (int h = 0; h < 2; ++h) { // (z0 + dzdx (fx - x0)) + dzdy (fy - y0) in double, rounded to float
    const __m256d zx = _mm256_add_pd(
        depth[h][0],
        _mm256_mul_pd(depth[h][1], _mm256_sub_pd(_mm256_cvtps_pd(half4(fx, h)), _mm256_cvtps_pd(half4(x0, h)))));
    const __m256d zy =
        _mm256_mul_pd(depth[h][2], _mm256_sub_pd(_mm256_cvtps_pd(half4(fy, h)), _mm256_cvtps_pd(half4(y0, h))));
    _mm_store_ps(q.fragDepth + 4 * h, _mm256_cvtpd_ps(_mm256_add_pd(zx, zy)));
  }
  for (int l = 0; l < 8; ++l) q.primitiveId[l] = t[l]->primitiveId, q.frontFacing[l] = t[l]->frontFacing;
  if constexpr (kVaryings) {
    __m256 b[8]; // b1x, b1y, b2x, b2y, invW[0..2], (the next field)
    for (int l = 0; l < 8; ++l) b[l] = _mm256_loadu_ps(&t[l]->b1x);
    transpose8(b);
    // pixelWeights, eight lanes wide.
    const __m256 dx = _mm256_sub_ps(fx, x0), dy = _mm256_sub_ps(fy, y0);
    const __m256 l1 = _mm256_add_ps(_mm256_mul_ps(b[0], dx), _mm256_mul_ps(b[1], dy));
    const __m256 l2 = _mm256_add_ps(_mm256_mul_ps(b[2], dx), _mm256_mul_ps(b[3], dy));
    const __m256 l0 = _mm256_sub_ps(_mm256_sub_ps(_mm256_set1_ps(1.0F), l1), l2);
    const __m256 p0 = _mm256_mul_ps(l0, b[4]), p1 = _mm256_mul_ps(l1, b[5]), p2 = _mm256_mul_ps(l2, b[6]);
    const __m256 inv = _mm256_div_ps(_mm256_set1_ps(1.0F), _mm256_add_ps(_mm256_add_ps(p0, p1), p2));
    alignas(32) float w1[8], w2[8];
    _mm256_store_ps(w1, _mm256_mul_ps(p1, inv));
    _mm256_store_ps(w2, _mm256_mul_ps(p2, inv));
    // v0 + w1 d1 + w2 d2 of each lane, a vector over (up to eight of) its varyings, then transposed.
    constexpr int kChunks = (N + 7) / 8;
    for (int c = 0; c < kChunks; ++c) {
      const int count = c + 1 < kChunks ? 8 : N - 8 * c; // varyings in this chunk
      const __m256i mask = _mm256_cmpgt_epi32(_mm256_set1_epi32(count), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
      __m256 r[8];
      for (int l = 0; l < 8; ++l) {
        const VaryingPlanes<N>& p = *v[l];
        const __m256 a = _mm256_maskload_ps(p.v0 + 8 * c, mask), d1 = _mm256_maskload_ps(p.d1 + 8 * c, mask);
        const __m256 d2 = _mm256_maskload_ps(p.d2 + 8 * c, mask);
        r[l] = _mm256_add_ps(_mm256_add_ps(a, _mm256_mul_ps(_mm256_set1_ps(w1[l]), d1)),
                             _mm256_mul_ps(_mm256_set1_ps(w2[l]), d2));
      }
      transpose8(r);
      for (int k = 0; k < count; ++k) _mm256_store_ps(q.varying[8 * c + k], r[k]);
    }
  }
}
#endif

#if defined(NPRT_BUILD_AVX2)
/// Pass 2 with colour writes off (a depth or primitive-id pass): the written pixels' primitive ids,
/// eight owners at a time, gathered from the tile's primitives' ids listed first, with no branch per
/// pixel (the per-pixel loop below spent 0.34 ms of the horse's depth-only frame on this); the
/// owners reset as that loop resets them.
template <int N> void writePrimitiveIds(std::span<const SetupTriangle<N>* const> prims, const Tile& tile,
                                        Framebuffer& fb, TileVisibility& vis) {
  std::uint32_t* prim = fb.pixels().primitiveId;
  thread_local std::vector<std::uint32_t> ids;
  if (prim) {
    if (ids.size() < prims.size()) ids.resize(prims.size());
    for (std::size_t k = 0; k < prims.size(); ++k) ids[k] = prims[k]->primitiveId;
  }
  const int width = fb.width();
  const __m256i none = _mm256_set1_epi32(-1);
  for (int ly = vis.minY; ly <= vis.maxY; ++ly) {
    std::uint32_t* owners = vis.owner + ly * kTileSize;
    for (int lx = vis.minX & ~7; lx <= vis.maxX; lx += 8) { // groups of 8 inside the tile's 64 columns
      const __m256i k = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(owners + lx));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(owners + lx), none);
      if (!prim) continue;
      // Written lanes: those with an owner (never one past the tile's edge, where pass 1 writes nothing).
      const __m256i written = _mm256_xor_si256(_mm256_cmpeq_epi32(k, none), none);
      const __m256i id =
          _mm256_mask_i32gather_epi32(_mm256_setzero_si256(), reinterpret_cast<const int*>(ids.data()), k, written, 4);
      _mm256_maskstore_epi32(
          reinterpret_cast<int*>(prim + static_cast<std::size_t>(tile.y0 + ly) * width + tile.x0 + lx), written, id);
    }
  }
}
#endif

} // namespace detail

/// Per-thread planes of a tile's deferred primitives (setup.hpp): entry k, for the tile's
/// primitive k, is made while stamp[k] is not the tile's stamp, then is valid for the tile.
template <int N> struct DeferredPlanes {
  std::vector<VaryingPlanes<N>> planes;
  std::vector<std::uint32_t> stamp;
  std::vector<std::uint32_t> needed; ///< the tile's primitives that own a pixel (a count says how many)
  std::uint32_t current = 0;
  void startTile(std::size_t primitives) {
    if (planes.size() < primitives) planes.resize(primitives);
    if (needed.size() < primitives) needed.resize(primitives);
    if (stamp.size() < primitives + 1) stamp.resize(primitives + 1, current); // + 1: the spare entry
    if (++current == 0) std::fill(stamp.begin(), stamp.end(), current++);     // wrapped: every entry stale
  }
  static DeferredPlanes& forThisThread() {
    thread_local DeferredPlanes p;
    return p;
  }
};

/// Rasterizes the primitives of one tile, in order, through the visibility buffer (see above).
/// Requires shadesVisibleOnly<Shader>() and no blending. `source` gives the varyings of a deferred
/// primitive's vertices for its planes (get(primitive, k, float* scratch) -> const float*, and prefetch(primitive)
/// ahead of it): only those that own a pixel are ever made (most of a dense mesh's triangles are hidden or
/// cover no pixel centre).
template <class Shader, class VertexSource>
void rasterizeTileVisible(std::span<const SetupTriangle<Shader::kVaryings>* const> prims, const Tile& tile,
                          const DrawState& state, const Shader& shader, Framebuffer& fb, TileCounts& counts,
                          const VertexSource& source) {
  constexpr int N = Shader::kVaryings;
  static_assert(shadesVisibleOnly<Shader>());
  TileVisibility& vis = TileVisibility::forThisThread();
  const std::uint64_t t0 = counts.timed ? nowNs() : 0;
  vis.reset();
  for (std::size_t k = 0; k < prims.size(); ++k) {
    if (k + 6 < prims.size()) {
      prefetchLine(prims[k + 6]);
      prefetchLine(reinterpret_cast<const char*>(prims[k + 6]) + 64);
    }
    detail::resolveVisibility(*prims[k], static_cast<std::uint32_t>(k), tile, state, fb, vis, counts);
  }
  const std::uint64_t t1 = counts.timed ? nowNs() : 0;
  counts.coverageNs += t1 - t0;
  if (vis.maxX < 0) return;
#if defined(NPRT_BUILD_AVX2)
  if (!state.colourWrite) {
    detail::writePrimitiveIds(prims, tile, fb, vis);
    if (counts.timed) counts.shadingNs += nowNs() - t1;
    return;
  }
#endif

  // Pass 2: the written pixels (scanned row by row within their bounds), kLanes at a time.
  Rgba8* colour = fb.pixels().colour;
  std::uint32_t* prim = fb.pixels().primitiveId;
  const int width = fb.width();
  constexpr int L = shaderLanes<Shader>();
  FragmentLanes<N, L> q;
  if constexpr (shaderDerivatives<Shader>()) // the derivatives not formed read as 0
    for (int k = 0; k < derivativesFrom<Shader>(); ++k)
      for (int l = 0; l < L; ++l) q.dVdx[k][l] = q.dVdy[k][l] = 0.0F;
  // The planes of the deferred primitives that own a pixel, first: listed in one scan of the
  // owners, then made in a row with the vertices a few primitives ahead prefetched (in tile order
  // they are scattered over the mesh; made on demand in pass 2, each waited for its cache misses).
  constexpr bool kInterpolate = readsVaryings<Shader>(); // shader.hpp
  if constexpr (!kInterpolate)
    for (int k = 0; k < N; ++k)
      for (int l = 0; l < L; ++l) q.varying[k][l] = 0.0F; // never read
  DeferredPlanes<N>& deferred = DeferredPlanes<N>::forThisThread();
  deferred.startTile(prims.size());
  std::uint32_t* const needed = deferred.needed.data();
  std::size_t neededCount = 0;
  if (state.colourWrite && kInterpolate) {
    // Owners marked without a branch (a pixel no one wrote marks the spare entry at the end), then
    // listed in submission order, in which neighbouring triangles share vertices, again without a
    // branch (whether a primitive owns a pixel follows no pattern: a mispredicted branch each).
    const auto spare = static_cast<std::uint32_t>(prims.size());
    std::uint32_t* const stamp = deferred.stamp.data();
    const std::uint32_t current = deferred.current;
    for (int ly = vis.minY; ly <= vis.maxY; ++ly)
      for (int lx = vis.minX; lx <= vis.maxX; ++lx) stamp[std::min(vis.owner[ly * kTileSize + lx], spare)] = current;
    for (std::uint32_t k = 0; k < spare; ++k) {
      needed[neededCount] = k;
      neededCount += stamp[k] == current;
    }
  }
  // Two stages ahead: the record's vertex ids (a line pass 1 never read), then the vertices.
  // Those that setup made the planes of (not deferred: clipped, rare) are passed over.
  constexpr std::size_t kAhead = 6;
  for (std::size_t j = 0; j < neededCount; ++j) {
    if (j + 2 * kAhead < neededCount) prefetchLine(prims[needed[j + 2 * kAhead]]->vertex);
    if (j + kAhead < neededCount)
      if (const SetupTriangle<N>& a = *prims[needed[j + kAhead]]; a.deferred) source.prefetch(a);
    const std::uint32_t k = needed[j];
    if (!prims[k]->deferred) continue;
    float scratch[3][N > 0 ? N : 1];
    const float* v[3];
    for (int i = 0; i < 3; ++i) v[i] = source.get(*prims[k], i, scratch[i]);
    deferred.planes[k].set(v[0], v[1], v[2]);
  }
  const std::uint64_t t2 = counts.timed ? nowNs() : 0;
  counts.planesNs += t2 - t1;
  std::size_t at[L];
  int lanes = 0;
  // Eight lanes interpolated together (interpolate8) where the AVX2 build has eight lanes and
  // varyings but no derivatives to form; lane by lane (interpolateLane) otherwise (without
  // varyings, the optimiser drops what the shader does not read, which leaves little).
#if defined(NPRT_BUILD_AVX2)
  constexpr bool kWide = L == 8 && kInterpolate && !shaderDerivatives<Shader>();
#else
  constexpr bool kWide = false;
#endif
  const SetupTriangle<N>* laneTriangle[8];
  const VaryingPlanes<N>* lanePlanes[8];
  int laneX[8], laneY[8];
  auto flush = [&] {
#if defined(NPRT_BUILD_AVX2)
    if constexpr (kWide) {
      for (int l = lanes; l < 8; ++l) // unused lanes repeat lane 0
        laneTriangle[l] = laneTriangle[0], lanePlanes[l] = lanePlanes[0], laneX[l] = laneX[0], laneY[l] = laneY[0];
      detail::interpolate8<kInterpolate>(laneTriangle, lanePlanes, laneX, laneY, q);
    }
#endif
    // Unused lanes repeat lane 0, so the shader sees only real fragments.
    for (int l = kWide ? L : lanes; l < L; ++l) {
      for (int k = 0; k < N; ++k) q.varying[k][l] = q.varying[k][0];
      if constexpr (shaderDerivatives<Shader>())
        for (int k = derivativesFrom<Shader>(); k < N; ++k) q.dVdx[k][l] = q.dVdx[k][0], q.dVdy[k][l] = q.dVdy[k][0];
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
    counts.shaded += static_cast<std::uint64_t>(lanes);
    lanes = 0;
  };
#if defined(NPRT_BUILD_AVX2)
  if constexpr (L == 8 && (kWide || !kInterpolate)) {
    // The written pixels listed eight owners at a time, in the same row-major order as the loop
    // below (so the same pixels share a call of the shader), with no branch per pixel: a group's
    // written lanes compressed onto the end of the list (owners, and pixels as ly * 64 + lx), then
    // taken eight at a time. Bounds rounded out to groups of 8 read only unwritten owners (pass 1
    // writes only inside the bounds, and earlier tiles reset what they scanned).
    alignas(32) std::uint32_t listOwner[16], listPixel[16];
    int listed = 0;
    auto take = [&](int n) { // the list's first n pixels into lanes 0 .. n - 1
      for (int l = 0; l < n; ++l) {
        const std::uint32_t k = listOwner[l];
        const int px = tile.x0 + static_cast<int>(listPixel[l] % kTileSize);
        const int py = tile.y0 + static_cast<int>(listPixel[l] / kTileSize);
        const SetupTriangle<N>& t = *prims[k];
        at[l] = static_cast<std::size_t>(py) * width + px;
        if (prim) prim[at[l]] = t.primitiveId;
        const VaryingPlanes<N>& planes = t.deferred ? deferred.planes[k] : t.planes();
        if constexpr (kWide)
          laneTriangle[l] = &t, lanePlanes[l] = &planes, laneX[l] = px, laneY[l] = py;
        else
          detail::interpolateLane<shaderDerivatives<Shader>(), derivativesFrom<Shader>(), kInterpolate>(t, planes, px,
                                                                                                        py, q, l);
      }
      lanes = n;
    };
    const __m256i none = _mm256_set1_epi32(-1), column = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    for (int ly = vis.minY; ly <= vis.maxY; ++ly) {
      std::uint32_t* owners = vis.owner + ly * kTileSize;
      for (int lx = vis.minX & ~7; lx <= vis.maxX; lx += 8) {
        const __m256i k = _mm256_load_si256(reinterpret_cast<const __m256i*>(owners + lx));
        const auto written =
            ~static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpeq_epi32(k, none)))) & 0xFFu;
        if (!written) continue;
        _mm256_store_si256(reinterpret_cast<__m256i*>(owners + lx), none);
        const __m256i pixel = _mm256_add_epi32(_mm256_set1_epi32(ly * kTileSize + lx), column);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(listOwner + listed), detail::compressLanes(k, written));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(listPixel + listed), detail::compressLanes(pixel, written));
        listed += std::popcount(written);
        if (listed < 8) continue;
        take(8);
        flush();
        listed -= 8;
        for (std::uint32_t* list : {listOwner, listPixel})
          _mm256_store_si256(reinterpret_cast<__m256i*>(list),
                             _mm256_load_si256(reinterpret_cast<const __m256i*>(list + 8)));
      }
    }
    take(listed);
  } else
#endif
  {
    // Groups of 4 owners (aligned) with no pixel written are skipped whole.
    const __m128i none = _mm_set1_epi32(-1);
    for (int ly = vis.minY; ly <= vis.maxY; ++ly) {
      std::uint32_t* owners = vis.owner + ly * kTileSize;
      const int py = tile.y0 + ly;
      for (int lx = vis.minX; lx <= vis.maxX; ++lx) {
        if ((lx & 3) == 0 && _mm_movemask_epi8(_mm_cmpeq_epi32(
                                 _mm_load_si128(reinterpret_cast<const __m128i*>(owners + lx)), none)) == 0xFFFF) {
          lx += 3;
          continue;
        }
        const std::uint32_t k = owners[lx];
        if (k == TileVisibility::kNone) continue;
        owners[lx] = TileVisibility::kNone;
        const int px = tile.x0 + lx;
        const std::size_t i = static_cast<std::size_t>(py) * width + px;
        const SetupTriangle<N>& t = *prims[k];
        if (prim) prim[i] = t.primitiveId;
        if (!state.colourWrite) continue; // primitive ids only: nothing to interpolate
        const VaryingPlanes<N>& planes = t.deferred ? deferred.planes[k] : t.planes();
        if constexpr (kWide)
          laneTriangle[lanes] = &t, lanePlanes[lanes] = &planes, laneX[lanes] = px, laneY[lanes] = py;
        else
          detail::interpolateLane<shaderDerivatives<Shader>(), derivativesFrom<Shader>(), kInterpolate>(t, planes, px,
                                                                                                        py, q, lanes);
        at[lanes++] = i;
        if (lanes == L) flush();
      }
    }
  }
  if (lanes > 0) flush();
  if (counts.timed) counts.shadingNs += nowNs() - t2;
}

} // namespace NPRT_ISA
} // namespace nprt::raster
