#pragma once
// Triangle setup: viewport transform, sub-pixel snapping, culling, integer edge functions and
// the float plane equations used for interpolation (after llvmpipe's lp_setup_tri.c).
//
// Fixed-point budget
//  - Window coordinates are snapped to 1/256 pixel (FIXED_ORDER 8, GL_SUBPIXEL_BITS = 8) after
//    subtracting the half-pixel offset, rounding to nearest even (llvmpipe's cvtps2dq), so pixel
//    centres fall on multiples of 256.
//  - The guard band (clip.hpp) keeps |x|, |y| < 2^14 pixels: fixed coordinates below 2^22, edge
//    deltas below 2^23, edge-function products below 2^46: exact in int64 with room to spare
//    (static_asserts below, from the framebuffer's largest side and the guard band).
//  - Coverage: a pixel centre p is inside when every edge function E_i(p) > 0, or = 0 on an edge
//    that owns its pixels. llvmpipe's tie-break (measured into an FBO, GL-RULES.md): left and
//    bottom edges are inclusive in window coordinates (y up). For a counter-clockwise triangle the
//    left edges are those going down (dy < 0), the bottom edges horizontal ones going right
//    (dy == 0, dx > 0). On an edge shared by two triangles the directions are opposite, so
//    exactly one of them owns each pixel on it: watertight.
//  - Interpolation uses float planes built from the unsnapped float window positions, as llvmpipe
//    does; only coverage uses the snapped ones.

#include "nprt/core/assert.hpp"
#include "nprt/raster/clip.hpp"
#include "nprt/raster/framebuffer.hpp"
#include "nprt/raster/isa.hpp"
#include "nprt/raster/lanes.hpp"
#include "nprt/raster/round.hpp"
#include "nprt/raster/state.hpp"

#include <glm/vec2.hpp>

#include <algorithm>
#include <bit>
#include <span>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace nprt::raster {
inline namespace NPRT_ISA {

inline constexpr int kSubpixelBits = 8;
inline constexpr std::int64_t kFixedOne = 1 << kSubpixelBits;

/// Window coordinates lie within the guard band about the viewport's centre (which lies within
/// half the largest framebuffer side of the origin): below 2^kWindowBits pixels in magnitude.
inline constexpr int kWindowBits = 14;
static_assert(kMaxFramebufferExtent / 2 + static_cast<int>(kGuardPixels) < (1 << kWindowBits),
              "window coordinates inside the guard band stay below 2^14 pixels");
static_assert(kWindowBits + kSubpixelBits < 31, "snapped coordinates fit an int32");
static_assert(2 * (kWindowBits + kSubpixelBits + 1) < 63, "edge deltas' products fit an int64");

struct Viewport {
  int x = 0, y = 0, width = 1, height = 1;
  /// Multisampling: every primitive's pixel bounds widened by this many 1/256 pixel (the samples'
  /// largest distance from the pixel centre, 96), so that one setup serves every sample.
  std::int32_t margin = 0;
};

/// An edge function E(px, py) = c + stepX * px + stepY * py at pixel (px, py), whose centre is
/// the fixed-point point (256 px, 256 py). Inside: E >= 0 (the bias for non-owning edges is in c).
struct Edge {
  std::int64_t c, stepX, stepY;
};

/// Varyings of vertex 0 and the differences v1 - v0, v2 - v0: interpolation computes
/// v0 + w1 (v1 - v0) + w2 (v2 - v0), and the differences are the same floats wherever taken
/// (at setup, or later for a deferred primitive: this one function makes them).
template <int N> struct VaryingPlanes {
  float v0[N > 0 ? N : 1], d1[N > 0 ? N : 1], d2[N > 0 ? N : 1];
  void set(const float* a, const float* b, const float* c) {
    for (int k = 0; k < N; ++k) {
      v0[k] = a[k];
      d1[k] = b[k] - a[k];
      d2[k] = c[k] - a[k];
    }
  }
};

/// A primitive ready to rasterize: a triangle, or a line as the parallelogram llvmpipe draws.
/// What coverage and depth read for every pixel of the bounds comes first, in two cache lines;
/// what interpolation reads only where the primitive is visible follows.
template <int N> struct alignas(64) SetupTriangle {
  Edge edge[3];               ///< a triangle's edges; a line's first three
  int minX, minY, maxX, maxY; ///< inclusive pixel bounds, already clamped to the viewport
  /// Window-space depth z0 + dzdx (x - x0) + dzdy (y - y0) (+ polygon offset), evaluated in double
  /// so that the only error left is the final rounding to the depth format.
  double z0, dzdx, dzdy;
  float x0, y0;
  std::uint32_t primitiveId;
  bool frontFacing;
  bool line; ///< a line's parallelogram: four edges
  /// The snapped vertices span less than kSmallExtent in x and in y, so every edge function over
  /// the primitive's bounds (and the 7 pixels a group of 8 lanes can overhang) fits an int32:
  /// |E| <= 2 * 2^14 * (2^14 + 8 * 256) < 2^30.
  bool small;
  /// No planes: they are made where the primitive is found visible, from the varyings of
  /// `vertex` (a deferred draw, draw.hpp).
  bool deferred;

  Edge lineEdge; ///< a line's fourth edge; for a triangle always true (c = 0, steps 0)
  // Interpolation: l1 = b1x (x - x0) + b1y (y - y0), likewise l2, l0 = 1 - l1 - l2 (window space);
  // with invW, left unset for a shader that reads no varyings (setupTriangles).
  float b1x, b1y, b2x, b2y;
  float invW[3]; ///< 1 / w_clip of each vertex, for perspective correction (GL 4.6 eq. 14.9)
  union {
    /// Deferred: the vertices' ids in their original order (for a draw with shared positions,
    /// their positions', draw.hpp).
    std::uint32_t vertex[3];
    /// Otherwise: where the varyings' planes are (planes(), setPlanes()). They are made at setup
    /// and kept beside the records (the chunk's, draw.hpp), not in them: a record is three cache
    /// lines whatever the varying count, and most records (a deferred draw's) have none. A record's
    /// size is memory that setup writes and coverage reads by the line, or whose lines the
    /// hardware prefetchers fetch unasked (measured on the horse at 1080p: 384-byte records made
    /// coverage some 8% slower than these 192-byte ones).
    /// As bytes: a pointer's alignment would make the record 64 bytes more.
    unsigned char planesAt[sizeof(const VaryingPlanes<N>*)];
  };

  SetupTriangle() {} // left uninitialised: setup writes every field it keeps
  const Edge& edgeAt(int e) const { return e < 3 ? edge[e] : lineEdge; }
  const VaryingPlanes<N>& planes() const {
    const VaryingPlanes<N>* p;
    std::memcpy(&p, planesAt, sizeof p);
    return *p;
  }
  void setPlanes(const VaryingPlanes<N>& p) {
    const VaryingPlanes<N>* q = &p;
    std::memcpy(planesAt, &q, sizeof q);
  }
};
static_assert(sizeof(SetupTriangle<32>) == 3 * 64);

/// Snapped extent (1/256 pixel) below which a primitive's edge functions fit 32 bits: 64 pixels.
inline constexpr std::int64_t kSmallExtent = std::int64_t{1} << 14;
static_assert(2 * kSmallExtent * (kSmallExtent + 9 * kFixedOne) < (std::int64_t{1} << 30),
              "a small primitive's edge functions over its bounds (a multisampling margin included) fit an int32");

struct WindowVertex {
  float x, y, z, invW;
};

/// Perspective division and viewport transform (GL 4.6 §13.8.1): x_w = (w/2) x_ndc + (x + w/2),
/// z_w = z_ndc / 2 + 1/2, with 1/w computed once and the multiply-add fused, as llvmpipe's draw
/// module does (lp_build_fmuladd; measured: without the fusion a vertex now and then snaps one
/// 1/256 step away from llvmpipe's); of a position's lanes (L: lanes.hpp) into out[0 .. 3].
template <class L> void toWindow(typename L::Float x, typename L::Float y, typename L::Float z, typename L::Float w,
                                 const Viewport& vp, typename L::Float (&out)[4]) {
  using F = typename L::Float;
  const float sx = 0.5F * static_cast<float>(vp.width), tx = static_cast<float>(vp.x) + sx;
  const float sy = 0.5F * static_cast<float>(vp.height), ty = static_cast<float>(vp.y) + sy;
  const F invW = F(1.0F) / w;
  out[0] = L::fma(x * invW, F(sx), F(tx));
  out[1] = L::fma(y * invW, F(sy), F(ty));
  out[2] = L::fma(z * invW, F(0.5F), F(0.5F));
  out[3] = invW;
}
inline WindowVertex toWindow(const glm::vec4& p, const Viewport& vp) {
  float w[4];
  toWindow<Lanes<1>>(p.x, p.y, p.z, p.w, vp, w);
  return {w[0], w[1], w[2], w[3]};
}

/// Round to nearest, ties to even, as cvtps2dq under the default MXCSR.
/// Inside the guard band |windowCoord| < 2^14, so the product fits an int32 with room to spare.
template <class L> typename L::Int snap(typename L::Float windowCoord) {
  using F = typename L::Float;
  return L::roundToInt((windowCoord - F(0.5F)) * F(static_cast<float>(kFixedOne)));
}
inline std::int64_t snap(float windowCoord) { return snap<Lanes<1>>(windowCoord); }

/// A vertex after the perspective division, the viewport transform and snapping: what triangle
/// setup reads of it, computed once per vertex in the vertex stage rather than once per triangle.
struct ProjectedVertex {
  WindowVertex w;
  std::int32_t X, Y; ///< snapped window position (inside the guard band: below 2^22 in magnitude)
};

/// toWindow, then snap, of a position's lanes into *out(l) for each lane l.
template <class L, class Out> void project(typename L::Float x, typename L::Float y, typename L::Float z,
                                           typename L::Float w, const Viewport& vp, Out out) {
  static_assert(sizeof(ProjectedVertex) == 24 && offsetof(ProjectedVertex, X) == 16);
  typename L::Float window[4];
  toWindow<L>(x, y, z, w, vp, window);
  // The record as floats (w: 4), then as int32 (X, Y: 4 and 5).
  L::storeRows(window, [&](int l) { return reinterpret_cast<float*>(out(l)); });
  L::storePairs(snap<L>(window[0]), snap<L>(window[1]),
                [&](int l) { return reinterpret_cast<std::int32_t*>(out(l)) + 4; });
}
inline ProjectedVertex project(const glm::vec4& clip, const Viewport& vp) {
  ProjectedVertex p;
  project<Lanes<1>>(clip.x, clip.y, clip.z, clip.w, vp, [&](int) { return &p; });
  return p;
}

/// The edge function's value at the state's sample (DrawState::sampleX, Y) less its value at the
/// pixel centre: steps are whole pixels (multiples of 256), so the sample's offset from the centre,
/// in 1/256 pixel, gives an exact integer. 0 without multisampling.
inline std::int64_t sampleOffset(const Edge& g, const DrawState& state) {
  return (g.stepX * (state.sampleX - 128) + g.stepY * (state.sampleY - 128)) / kFixedOne;
}

inline Edge makeEdge(std::int64_t xi, std::int64_t yi, std::int64_t xj, std::int64_t yj) {
  const std::int64_t dx = xj - xi, dy = yj - yi;
  const bool owns = dy < 0 || (dy == 0 && dx > 0); // left or bottom edge (see above)
  // E(P) = dx (Py - yi) - dy (Px - xi), P = 256 (px, py).
  return {dy * xi - dx * yi - (owns ? 0 : 1), -dy * kFixedOne, dx * kFixedOne};
}

/// The pixels whose centres (256 px, 256 py) can lie in the hull of the fixed-point points: px from
/// ceil(min X / 256) to floor(max X / 256), likewise py, clamped to the viewport (C++20's >> of a
/// negative number is the arithmetic shift: floor division by 256). False when empty. Also sets
/// `small` (kSmallExtent).
template <std::size_t K, class Setup> [[gnu::always_inline]] inline bool
pixelBounds(const std::int64_t (&X)[K], const std::int64_t (&Y)[K], const Viewport& vp, Setup& out) {
  // The guard band's promise (clip.hpp), on which the fixed-point budget above rests.
  for (std::size_t i = 0; i < K; ++i)
    NPRT_ASSERT(std::abs(X[i]) < (std::int64_t{1} << (kWindowBits + kSubpixelBits)) &&
                std::abs(Y[i]) < (std::int64_t{1} << (kWindowBits + kSubpixelBits)));
  std::int64_t minX = X[0], maxX = X[0], minY = Y[0], maxY = Y[0];
  for (std::size_t i = 1; i < K; ++i) {
    minX = std::min(minX, X[i]), maxX = std::max(maxX, X[i]);
    minY = std::min(minY, Y[i]), maxY = std::max(maxY, Y[i]);
  }
  const std::int64_t m = vp.margin;
  out.minX = static_cast<int>(std::max<std::int64_t>(-((m - minX) >> kSubpixelBits), vp.x));
  out.maxX = static_cast<int>(std::min<std::int64_t>((maxX + m) >> kSubpixelBits, vp.x + vp.width - 1));
  out.minY = static_cast<int>(std::max<std::int64_t>(-((m - minY) >> kSubpixelBits), vp.y));
  out.maxY = static_cast<int>(std::min<std::int64_t>((maxY + m) >> kSubpixelBits, vp.y + vp.height - 1));
  out.small = maxX - minX < kSmallExtent && maxY - minY < kSmallExtent;
  return out.minX <= out.maxX && out.minY <= out.maxY;
}

/// Minimum resolvable difference r of glPolygonOffset for the depth format: 1 / (2^24 - 1) for
/// D24 (Mesa's util_get_depth_format_mrd); for D32F 2^(e - 23) with e the exponent of the largest
/// |z| of the triangle (GL 4.6 §14.6.5).
inline float minimumResolvableDifference(bool d32f, float maxAbsZ) {
  if (!d32f) return 1.0F / static_cast<float>(kD24Max); // 2^24 - 1 is exact in float
  int e = 0;
  std::frexp(maxAbsZ, &e); // maxAbsZ = m 2^e, m in [0.5, 1): IEEE exponent is e - 1
  return std::ldexp(1.0F, e - 1 - 23);
}

/// glPolygonOffset's o for a triangle of window depths zw and depth slopes dzdx, dzdy; 0 without one.
inline double polygonOffset(const DrawState& state, bool d32f, const float (&zw)[3], double dzdx, double dzdy) {
  if (state.offsetFactor == 0.0F && state.offsetUnits == 0.0F) return 0.0;
  const float maxZ = std::max({std::abs(zw[0]), std::abs(zw[1]), std::abs(zw[2])});
  return state.offsetFactor * std::max(std::abs(dzdx), std::abs(dzdy)) +
         static_cast<double>(minimumResolvableDifference(d32f, maxZ)) * state.offsetUnits;
}

namespace detail {

/// The steps of triangle setup (setupTriangles, below) over the lanes of L, one member each, and
/// what they make: vertex k of the lanes' triangles as lanes, the mask of the lanes still
/// accepted, then each step's results.
template <class L> struct SetupLanes {
  using F = typename L::Float;
  using I = typename L::Int;
  using I64 = typename L::Int64;
  using D = typename L::Double;
  static constexpr int W = L::kWidth;
  F xw[3], yw[3], zw[3], iw[3]; ///< window x, y, z and 1/w
  I X[3], Y[3];                 ///< snapped x, y
  unsigned accept;
  typename L::Bool64 front;
  unsigned frontBits, smallBits;
  I minPX, minPY, maxPX, maxPY;
  I64 ec[3], esx[3], esy[3]; ///< the edge functions' constants and steps
  F b1x, b1y, b2x, b2y;
  D z0, dzdx, dzdy;

  [[gnu::always_inline]] void load(const ProjectedVertex* const (&v)[W][3], int count) {
    for (int k = 0; k < 3; ++k) {
      F w[4];
      L::rows([&](int l) { return &v[l][k]->w.x; }, w);
      xw[k] = w[0], yw[k] = w[1], zw[k] = w[2], iw[k] = w[3];
      L::pairs([&](int l) { return &v[l][k]->X; }, X[k], Y[k]);
    }
    accept = (1u << count) - 1u;
    // The guard band's promise (clip.hpp), on which the fixed-point budget above rests.
    constexpr std::int32_t kLimit = 1 << (kWindowBits + kSubpixelBits);
    for (int k = 0; k < 3; ++k)
      NPRT_ASSERT((~L::bits(X[k] < I(kLimit) && -X[k] < I(kLimit) && Y[k] < I(kLimit) && -Y[k] < I(kLimit)) & accept) ==
                  0);
  }

  /// Orientation and culling: det of the snapped vertices, exact in int64.
  [[gnu::always_inline]] void cull(const DrawState& state) {
    const I64 det =
        L::mul32(L::widen(X[1] - X[0]), L::widen(Y[2] - Y[0])) - L::mul32(L::widen(X[2] - X[0]), L::widen(Y[1] - Y[0]));
    front = det > I64(0);
    frontBits = L::bits(front);
    accept &= ~L::bits(det == I64(0));
    if (state.cull == CullMode::Back) accept &= frontBits;
    if (state.cull == CullMode::Front) accept &= ~frontBits;
  }

  /// The pixels whose centres (256 px, 256 py) can lie in the hull of the snapped vertices: px
  /// from ceil(min X / 256) to floor(max X / 256), likewise py, clamped to the viewport (>> of a
  /// negative number is the arithmetic shift: floor division by 256); `small`: kSmallExtent.
  [[gnu::always_inline]] void bound(const Viewport& vp) {
    const I minX = L::min(X[0], L::min(X[1], X[2])), maxX = L::max(X[0], L::max(X[1], X[2]));
    const I minY = L::min(Y[0], L::min(Y[1], Y[2])), maxY = L::max(Y[0], L::max(Y[1], Y[2]));
    const I m(vp.margin); // multisampling's margin (Viewport)
    minPX = L::max(-((m - minX) >> kSubpixelBits), I(vp.x));
    maxPX = L::min((maxX + m) >> kSubpixelBits, I(vp.x + vp.width - 1));
    minPY = L::max(-((m - minY) >> kSubpixelBits), I(vp.y));
    maxPY = L::min((maxY + m) >> kSubpixelBits, I(vp.y + vp.height - 1));
    accept &= ~L::bits(minPX > maxPX || minPY > maxPY);
    const I extent(static_cast<std::int32_t>(kSmallExtent));
    smallBits = L::bits(maxX - minX < extent && maxY - minY < extent);
  }

  /// Edges of the counter-clockwise order (0, 1, 2) or (0, 2, 1) (the edge rules above then apply
  /// as they are): E(P) = dx (Py - yi) - dy (Px - xi), P = 256 (px, py), minus 1 on an edge that
  /// does not own its pixels.
  [[gnu::always_inline]] void edges() {
    const I64 ex[3] = {L::widen(X[0]), L::select(L::widen(X[2]), L::widen(X[1]), front),
                       L::select(L::widen(X[1]), L::widen(X[2]), front)};
    const I64 ey[3] = {L::widen(Y[0]), L::select(L::widen(Y[2]), L::widen(Y[1]), front),
                       L::select(L::widen(Y[1]), L::widen(Y[2]), front)};
    for (int e = 0; e < 3; ++e) { // from vertex e to vertex e + 1
      const I64 xi = ex[e], yi = ey[e], dx = ex[(e + 1) % 3] - xi, dy = ey[(e + 1) % 3] - yi;
      const auto owns = dy < I64(0) || (dy == I64(0) && dx > I64(0)); // left or bottom edge
      const I64 c = L::mul32(dy, xi) - L::mul32(dx, yi);
      ec[e] = L::select(c - I64(1), c, owns);
      esx[e] = (I64(0) - dy) << kSubpixelBits;
      esy[e] = dx << kSubpixelBits;
    }
  }

  /// A triangle whose bounds hold at most 4 pixel centres and covers none of them produces no
  /// fragment: rejected here, before its planes are made and it is binned (most triangles of a
  /// dense mesh are like this; nothing drawn changes). Centre j of a bound w pixels wide is
  /// (j mod w, j div w) from its corner, for j below w h. Tested for every lane, with or without
  /// such a bound: which groups of four have one follows no pattern, and the branch, mispredicted,
  /// cost more than the test (measured on the horse); one triangle at a time, the branch is cheaper.
  [[gnu::always_inline]] void rejectUncoveredTiny() {
    const I w = maxPX - minPX + I(1), cells = w * (maxPY - minPY + I(1));
    const unsigned tinyBits = L::bits(I(5) > cells) & accept;
    if (W == 1 && !tinyBits) return;
    const auto w1 = w == I(1), w2 = w == I(2);
    const I ox[4] = {I(0), L::select(I(1), I(0), w1), L::select(L::select(I(2), I(0), w2), I(0), w1),
                     L::select(L::select(I(3), I(1), w2), I(0), w1)};
    const I oy[4] = {I(0), L::select(I(0), I(1), w1), L::select(L::select(I(0), I(1), w2), I(2), w1),
                     L::select(L::select(I(0), I(1), w2), I(3), w1)};
    unsigned covered = 0;
    for (int j = 0; j < 4; ++j) {
      const I64 px = L::widen(minPX + ox[j]), py = L::widen(minPY + oy[j]);
      I64 any = I64(0);
      for (int e = 0; e < 3; ++e) any = any | (ec[e] + L::mul32(esx[e], px) + L::mul32(esy[e], py));
      covered |= ~L::bits(any < I64(0)) & L::bits(cells > I(j));
    }
    accept &= ~(tinyBits & ~covered);
  }

  /// Barycentric planes from the float positions, in the original vertex order (attributes follow
  /// their vertices; only the edge functions care about orientation), in double: l1 = b1x (x - x0)
  /// + b1y (y - y0), likewise l2; and the depth plane (+ polygon offset). Rejects zero and
  /// non-finite areas.
  template <bool kBarycentric> [[gnu::always_inline]] void planes(const DrawState& state, bool d32f) {
    const D x0 = L::widen(xw[0]), y0 = L::widen(yw[0]);
    z0 = L::widen(zw[0]);
    const D ex1 = L::widen(xw[1]) - x0, ey1 = L::widen(yw[1]) - y0;
    const D ex2 = L::widen(xw[2]) - x0, ey2 = L::widen(yw[2]) - y0;
    const D area = ex1 * ey2 - ex2 * ey1;
    accept &= L::bits(L::abs(area) > D(0.0) && L::abs(area) < D(HUGE_VAL));
    if (!accept) return;
    if constexpr (kBarycentric) {
      b1x = L::narrow(ey2 / area), b1y = L::narrow(-ex2 / area);
      b2x = L::narrow(-ey1 / area), b2y = L::narrow(ex1 / area);
    }
    const D dz1 = L::widen(zw[1]) - z0, dz2 = L::widen(zw[2]) - z0;
    dzdx = (dz1 * ey2 - dz2 * ey1) / area, dzdy = (dz2 * ex1 - dz1 * ex2) / area;
    if (state.offsetFactor == 0.0F && state.offsetUnits == 0.0F) {
      z0 = z0 + D(0.0); // as polygonOffset's 0 is added
      return;
    }
    alignas(32) double z[W];
    for (int l = 0; l < W; ++l) {
      const float zl[3] = {L::lane(zw[0], l), L::lane(zw[1], l), L::lane(zw[2], l)};
      z[l] = zl[0] + polygonOffset(state, d32f, zl, L::lane(dzdx, l), L::lane(dzdy, l));
    }
    z0 = L::loadDouble(z);
  }

  /// The accepted lanes' records, by runs of four fields: each run's lanes transposed into one
  /// row per record (the layout asserted here), rather than some thirty scalar fields a record,
  /// each a load and a store (a tenth of setup's time on the horse, measured).
  template <bool kBarycentric, int N>
  [[gnu::always_inline]] void store(const std::uint32_t (&primitiveId)[W], SetupTriangle<N>* out) const {
    using S = SetupTriangle<N>;
    static_assert(offsetof(S, edge) == 0 && sizeof(Edge) == 24 && offsetof(S, minX) == 72 && offsetof(S, minY) == 76 &&
                  offsetof(S, maxX) == 80 && offsetof(S, maxY) == 84 && offsetof(S, z0) == 88 &&
                  offsetof(S, dzdx) == 96 && offsetof(S, dzdy) == 104 && offsetof(S, x0) == 112 &&
                  offsetof(S, y0) == 116 && offsetof(S, lineEdge) == 128 && offsetof(S, b1x) == 152 &&
                  offsetof(S, b1y) == 156 && offsetof(S, b2x) == 160 && offsetof(S, b2y) == 164 &&
                  offsetof(S, invW) == 168 && offsetof(S, vertex) == 180);
    typename L::Row64 edgesA[W], edgesB[W], depthPlane[W]; // bytes 0-32, 32-64, 88-120
    typename L::Row32 bounds[W], bary[W], invW[W];         // bytes 72-88, 152-168, 168-184
    L::transpose(ec[0], esx[0], esy[0], ec[1], edgesA);    // edge 0, edge 1's constant
    L::transpose(esx[1], esy[1], ec[2], esx[2], edgesB);   // edge 1's steps, edge 2's constant and x step
    L::transpose(minPX, minPY, maxPX, maxPY, bounds);
    L::transpose(L::asInt64(z0), L::asInt64(dzdx), L::asInt64(dzdy), L::pair(xw[0], yw[0]), depthPlane);
    if constexpr (kBarycentric) {
      L::transpose(b1x, b1y, b2x, b2y, bary);
      L::transpose(iw[0], iw[1], iw[2], iw[2], invW); // the fourth lane: `vertex`, which the caller writes
    }
    unsigned written = 0;
    for (unsigned m = accept; m; m &= m - 1) {
      const int l = std::countr_zero(m);
      SetupTriangle<N>& o = out[written++];
      char* const bytes = reinterpret_cast<char*>(&o);
      L::storeRow(bytes, edgesA[l]);
      L::storeRow(bytes + 32, edgesB[l]);
      o.edge[2].stepY = L::lane(esy[2], l);
      L::storeRow(bytes + 72, bounds[l]);
      L::storeRow(bytes + 88, depthPlane[l]);
      o.primitiveId = primitiveId[l];
      o.frontFacing = (frontBits >> l) & 1u;
      o.line = false;
      o.small = (smallBits >> l) & 1u;
      o.lineEdge = {0, 0, 0};
      if constexpr (kBarycentric) {
        L::storeRow(bytes + 152, bary[l]);
        L::storeRow(bytes + 168, invW[l]);
      }
    }
  }
};

} // namespace detail

/// Triangle setup of W = L::kWidth triangles at a time, written once over the lane type L
/// (lanes.hpp: width 1 for one triangle, 4 in the AVX2 build for the deferred path's queue,
/// draw.hpp): triangle v[l] (lanes l < count; the others never accepted), from vertices already
/// inside the clip volume, projected. Returns the mask of the lanes it accepts, those not culled,
/// of non-zero area after snapping and covering a pixel centre of the viewport; their records, all
/// but `deferred` and `vertex`, go to out[0], out[1], ... in lane order. Without kBarycentric,
/// interpolation's fields (b1x .. b2y, invW) are not made: for a shader that reads no varyings
/// (shader.hpp, readsVaryings), which never reads them.
///
/// Four lanes give each triangle the bits one gives it: the snapped coordinates are below 2^22
/// and their differences below 2^23 (above), so det, the edge constants and the edge functions at
/// the pixels of a small bound are exact int64 products of int32 values; the planes are the same
/// double operations in the same order (no contraction: -std=c++20, and intrinsics), rounded to
/// float to nearest even; the polygon offset, rare and with a frexp for D32F, is polygonOffset()
/// per lane. Lanes spare the branches that a triangle's orientation, bounds and culling cost one
/// at a time (the horse's triangles face either way at random: a mispredicted branch each); one
/// triangle at a time, the early exits are branches.
template <class L, bool kBarycentric = true, int N> [[gnu::always_inline]] inline unsigned
setupTriangles(const ProjectedVertex* const (&v)[L::kWidth][3], int count, const Viewport& vp, const DrawState& state,
               bool d32f, const std::uint32_t (&primitiveId)[L::kWidth], SetupTriangle<N>* out) {
  constexpr bool kOne = L::kWidth == 1;
  detail::SetupLanes<L> s;
  s.load(v, count);
  s.cull(state);
  if (kOne && !s.accept) return 0;
  s.bound(vp);
  if (kOne && !s.accept) return 0;
  s.edges();
  if (vp.margin == 0) s.rejectUncoveredTiny(); // multisampled, a sample may be covered where no centre is
  s.template planes<kBarycentric>(state, d32f);
  if (!s.accept) return 0;
  s.template store<kBarycentric>(primitiveId, out);
  return s.accept;
}

/// setupTriangles of one triangle, (pa, pb, pc): false when it is not accepted.
template <int N>
[[gnu::always_inline]] inline bool setupTriangleCoverage(const ProjectedVertex& pa, const ProjectedVertex& pb,
                                                         const ProjectedVertex& pc, const Viewport& vp,
                                                         const DrawState& state, bool d32f, std::uint32_t primitiveId,
                                                         SetupTriangle<N>& out) {
  const ProjectedVertex* const v[1][3] = {{&pa, &pb, &pc}};
  return setupTriangles<Lanes<1>>(v, 1, vp, state, d32f, {primitiveId}, &out) != 0;
}

/// The same with the varyings (`a`..`c`) of the projected vertices: the planes made now, into
/// `planes`, which `out` points to (a caller that moves them points it again: draw.hpp).
template <int N> bool setupTriangle(const ProjectedVertex& pa, const ProjectedVertex& pb, const ProjectedVertex& pc,
                                    const ClipVertex<N>& a, const ClipVertex<N>& b, const ClipVertex<N>& c,
                                    const Viewport& vp, const DrawState& state, bool d32f, std::uint32_t primitiveId,
                                    SetupTriangle<N>& out, VaryingPlanes<N>& planes) {
  if (!setupTriangleCoverage(pa, pb, pc, vp, state, d32f, primitiveId, out)) return false;
  out.deferred = false;
  planes.set(a.varying.data(), b.varying.data(), c.varying.data());
  out.setPlanes(planes);
  return true;
}

/// The same from clip-space vertices (clipped ones, the pixel trace): projected here.
template <int N> bool setupTriangle(const ClipVertex<N>& a, const ClipVertex<N>& b, const ClipVertex<N>& c,
                                    const Viewport& vp, const DrawState& state, bool d32f, std::uint32_t primitiveId,
                                    SetupTriangle<N>& out, VaryingPlanes<N>& planes) {
  return setupTriangle(project(a.position, vp), project(b.position, vp), project(c.position, vp), a, b, c, vp, state,
                       d32f, primitiveId, out, planes);
}

} // namespace NPRT_ISA
} // namespace nprt::raster
