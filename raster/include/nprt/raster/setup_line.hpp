#pragma once
// Line setup, apart from triangle setup as llvmpipe keeps lp_setup_line.c apart from
// lp_setup_tri.c: a segment becomes the parallelogram of a SetupTriangle (three edges and
// `lineEdge`), rasterized by the triangle code with attributes interpolated along the major axis.

#include "nprt/raster/setup.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

namespace nprt::raster {
inline namespace NPRT_ISA {

namespace detail {

/// Where a segment's ends go (lp_setup_line.c, GL 4.6 §14.5 for non-smooth, non-multisampled
/// lines): its major axis, which input vertex starts it after the swap, and how far each end
/// moves along it so that the diamond-exit rule decides whether its end pixel is drawn.
struct LineEnds {
  bool xMajor = true;
  int first = 0, second = 1; ///< after the swap: which input vertex is "v1" and which "v2"
  float xOff = 0, yOff = 0, xOffEnd = 0, yOffEnd = 0;
};

/// The ends of the segment (xw[0], yw[0]) - (xw[1], yw[1]), of non-zero length, in window coordinates.
inline LineEnds lineEnds(const float xw[2], const float yw[2]) {
  // Names as in lp_setup_line.c: v1 = a, v2 = b, d = v1 - v2.
  const float dx = xw[0] - xw[1], dy = yw[0] - yw[1];
  auto sign = [](float f) { return f >= 0.0F; };
  auto frac = [](float f) { return f - std::floor(f); };
  // Position of each end relative to its pixel centre.
  const float x1diff = xw[0] - std::floor(xw[0]) - 0.5F, y1diff = yw[0] - std::floor(yw[0]) - 0.5F;
  float x2diff = xw[1] - std::floor(xw[1]) - 0.5F, y2diff = yw[1] - std::floor(yw[1]) - 0.5F;
  LineEnds e;
  e.xMajor = std::abs(dx) >= std::abs(dy);
  if (e.xMajor) {
    const float dydx = dy / dx;
    if (y2diff == -0.5F && dy < 0.0F) y2diff = 0.5F;
    // Diamond-exit rule at the start: drawn if the segment leaves the start pixel's diamond.
    bool drawStart, drawEnd;
    if (std::abs(x1diff) + std::abs(y1diff) < 0.5F)
      drawStart = true;
    else if (sign(x1diff) == sign(-dx))
      drawStart = false;
    else if (sign(-y1diff) != sign(dy))
      drawStart = true;
    else {
      const float yi = frac(yw[0]) + x1diff * dydx;
      drawStart = yi < 1.0F && yi > 0.0F;
    }
    if (std::abs(x2diff) + std::abs(y2diff) < 0.5F)
      drawEnd = false;
    else if (sign(x2diff) != sign(-dx))
      drawEnd = false;
    else if (sign(-y2diff) == sign(dy))
      drawEnd = true;
    else {
      const float yi = frac(yw[1]) + x2diff * dydx;
      drawEnd = yi < 1.0F && yi > 0.0F;
    }
    if (dx < 0.0F) {
      std::swap(e.first, e.second);
      if ((x1diff <= 0.0F) != drawStart) e.xOffEnd = -x1diff - 0.5F, e.yOffEnd = e.xOffEnd * dydx;
      if ((x2diff > 0.0F) != drawEnd) e.xOff = -x2diff - 0.5F, e.yOff = e.xOff * dydx;
    } else {
      if ((x1diff > 0.0F) != drawStart) e.xOff = -x1diff + 0.5F, e.yOff = e.xOff * dydx;
      if ((x2diff <= 0.0F) != drawEnd) e.xOffEnd = -x2diff + 0.5F, e.yOffEnd = e.xOffEnd * dydx;
    }
  } else {
    const float dxdy = dx / dy;
    if (x2diff == -0.5F && dx < 0.0F) x2diff = 0.5F;
    bool drawStart, drawEnd;
    if (std::abs(x1diff) + std::abs(y1diff) < 0.5F)
      drawStart = true;
    else if (sign(-y1diff) == sign(dy))
      drawStart = false;
    else if (sign(x1diff) != sign(-dx))
      drawStart = true;
    else {
      const float xi = frac(xw[0]) + y1diff * dxdy;
      drawStart = xi < 1.0F && xi > 0.0F;
    }
    if (std::abs(x2diff) + std::abs(y2diff) < 0.5F)
      drawEnd = false;
    else if (sign(-y2diff) != sign(dy))
      drawEnd = false;
    else if (sign(x2diff) == sign(-dx))
      drawEnd = true;
    else {
      const float xi = frac(xw[1]) + y2diff * dxdy;
      drawEnd = xi < 1.0F && xi >= 0.0F;
    }
    // Whether the unmoved parallelogram already draws each end pixel, under the fill rule of
    // setup.hpp (the min-y edge owned: llvmpipe's rule into an FBO, bottom_edge_rule off).
    if (dy > 0.0F) {
      std::swap(e.first, e.second);
      if ((y1diff > 0.0F) != drawStart) e.yOffEnd = -y1diff + 0.5F, e.xOffEnd = e.yOffEnd * dxdy;
      if ((y2diff <= 0.0F) != drawEnd) e.yOff = -y2diff + 0.5F, e.xOff = e.yOff * dxdy;
    } else {
      if ((y1diff <= 0.0F) != drawStart) e.yOff = -y1diff - 0.5F, e.xOff = e.yOff * dxdy;
      if ((y2diff > 0.0F) != drawEnd) e.yOffEnd = -y2diff - 0.5F, e.xOffEnd = e.yOffEnd * dxdy;
    }
  }
  return e;
}

/// The parallelogram of the ends moved by their offsets, widened by halfWidth (fixed point) in
/// the minor direction, as X, Y (fixed point, counter-clockwise or clockwise).
inline void lineCorners(const float xw[2], const float yw[2], const LineEnds& e, std::int64_t halfWidth,
                        std::int64_t (&X)[4], std::int64_t (&Y)[4]) {
  const std::int64_t ax = snap(xw[e.first] + e.xOff), ay = snap(yw[e.first] + e.yOff);
  const std::int64_t bx = snap(xw[e.second] + e.xOffEnd), by = snap(yw[e.second] + e.yOffEnd);
  if (e.xMajor) {
    X[0] = ax, Y[0] = ay - halfWidth, X[1] = bx, Y[1] = by - halfWidth;
    X[2] = bx, Y[2] = by + halfWidth, X[3] = ax, Y[3] = ay + halfWidth;
  } else {
    X[0] = ax - halfWidth, Y[0] = ay, X[1] = bx - halfWidth, Y[1] = by;
    X[2] = bx + halfWidth, Y[2] = by, X[3] = ax + halfWidth, Y[3] = ay;
  }
}

/// A multisampled line's rectangle (GL 4.6 §14.5.4: the segment widened by width / 2 on each
/// side, perpendicular to it, ends not moved), as llvmpipe's rectangular lines make it: the
/// perpendicular offset (-dy, dx) width / (2 |d|) snapped on its own, then subtracted from and
/// added to the snapped ends.
inline void rectangleCorners(const float xw[2], const float yw[2], float width, std::int64_t (&X)[4],
                             std::int64_t (&Y)[4]) {
  const float dx = xw[0] - xw[1], dy = yw[0] - yw[1];
  const float scale = (width * 0.5F) / std::sqrt(dx * dx + dy * dy);
  const std::int64_t tx = roundToInt(-dy * scale * static_cast<float>(kFixedOne));
  const std::int64_t ty = roundToInt(dx * scale * static_cast<float>(kFixedOne));
  const std::int64_t ax = snap(xw[0]), ay = snap(yw[0]);
  const std::int64_t bx = snap(xw[1]), by = snap(yw[1]);
  X[0] = ax - tx, Y[0] = ay - ty, X[1] = bx - tx, Y[1] = by - ty;
  X[2] = bx + tx, Y[2] = by + ty, X[3] = ax + tx, Y[3] = ay + ty;
}

/// The quadrilateral X, Y as a line's edges, oriented counter-clockwise so that makeEdge's
/// ownership rule applies; false when it has no area or lies off the viewport.
template <int N>
bool lineQuad(const std::int64_t (&X)[4], const std::int64_t (&Y)[4], const Viewport& vp, SetupTriangle<N>& out) {
  // Orient counter-clockwise (shoelace), so that makeEdge's ownership rule applies.
  std::int64_t area2 = 0;
  for (int i = 0; i < 4; ++i) area2 += X[i] * Y[(i + 1) % 4] - X[(i + 1) % 4] * Y[i];
  if (area2 == 0) return false;
  int o[4] = {0, 1, 2, 3};
  if (area2 < 0) std::swap(o[1], o[3]);
  for (int e = 0; e < 3; ++e) out.edge[e] = makeEdge(X[o[e]], Y[o[e]], X[o[e + 1]], Y[o[e + 1]]);
  out.lineEdge = makeEdge(X[o[3]], Y[o[3]], X[o[0]], Y[o[0]]);
  out.line = true;
  out.deferred = false;

  return pixelBounds(X, Y, vp, out);
}

/// llvmpipe's binning of a multisampled line (lp_setup_line.c, measured against it): its bounds
/// are the pixels [ceil(min x), ceil(max x) - 1] of the corners (y likewise: the bottom-left
/// rule's adjustment is off for a GL framebuffer) in window coordinates, which with
/// multisampling have no half-pixel offset; empty bounds drop the line (a 0.5-pixel horizontal segment inside one pixel
/// column covers no sample), and only the 64 x 64 tiles they touch rasterize it, over whole tiles. `out`'s bounds are
/// clamped to those tiles; false when the line is dropped.
template <int N> bool binLikeLlvmpipe(const std::int64_t (&X)[4], const std::int64_t (&Y)[4], SetupTriangle<N>& out) {
  constexpr int kLlvmpipeTile = 64;
  // The corners as llvmpipe snaps them with multisampling: without the half-pixel offset.
  auto bounds = [](const std::int64_t(&c)[4], int& lo, int& hi) {
    const std::int64_t a = std::min({c[0], c[1], c[2], c[3]}) + kFixedOne / 2;
    const std::int64_t b = std::max({c[0], c[1], c[2], c[3]}) + kFixedOne / 2;
    lo = static_cast<int>((a + kFixedOne - 1) >> kSubpixelBits);
    hi = static_cast<int>(((b + kFixedOne - 1) >> kSubpixelBits) - 1);
    return lo <= hi;
  };
  int x0, x1, y0, y1;
  if (!bounds(X, x0, x1) || !bounds(Y, y0, y1)) return false;
  out.minX = std::max(out.minX, x0 & ~(kLlvmpipeTile - 1)), out.maxX = std::min(out.maxX, x1 | (kLlvmpipeTile - 1));
  out.minY = std::max(out.minY, y0 & ~(kLlvmpipeTile - 1)), out.maxY = std::min(out.maxY, y1 | (kLlvmpipeTile - 1));
  return out.minX <= out.maxX && out.minY <= out.maxY;
}

/// Interpolation between the unmoved ends, l1 = (x - x0) / (x1 - x0) along the major axis ("the
/// preferred wide-lines formula") or, for a rectangular line, l1 = ((p - p0) . d) / |d|^2, the
/// projection onto the segment d = p1 - p0 (lp_setup_line.c keeps both components of d then,
/// 1 / |d|^2 in float): varyings, 1/w and depth.
template <int N> void lineInterpolation(const ClipVertex<N>& a, const ClipVertex<N>& b, const float xw[2],
                                        const float yw[2], const float zw[2], const float invW[2], bool xMajor,
                                        bool rectangular, SetupTriangle<N>& out, VaryingPlanes<N>& planes) {
  out.x0 = xw[0], out.y0 = yw[0];
  const float dMajor = xMajor ? xw[1] - xw[0] : yw[1] - yw[0];
  const float dx = xw[1] - xw[0], dy = yw[1] - yw[0];
  const float invArea = 1.0F / (dx * dx + dy * dy);
  if (rectangular) {
    out.b1x = dx * invArea, out.b1y = dy * invArea;
  } else {
    out.b1x = xMajor ? 1.0F / dMajor : 0.0F;
    out.b1y = xMajor ? 0.0F : 1.0F / dMajor;
  }
  out.b2x = out.b2y = 0.0F;
  for (int i = 0; i < 3; ++i) out.invW[i] = invW[i < 2 ? i : 1];
  for (int k = 0; k < N; ++k) {
    planes.v0[k] = a.varying[k];
    planes.d1[k] = planes.d2[k] = b.varying[k] - a.varying[k]; // l2 = 0: d2 never contributes
  }
  out.setPlanes(planes);
  out.z0 = zw[0];
  const double dz = double(zw[1]) - zw[0];
  if (rectangular) {
    // Measured on llvmpipe: a multisampled line's depth is its plane's value half a pixel up and
    // to the right of the sample (its coefficients keep the half-pixel offset that its
    // multisampled rasterization drops); a triangle's is the sample's own.
    out.dzdx = dz * dx * invArea, out.dzdy = dz * dy * invArea;
    out.z0 += 0.5 * (out.dzdx + out.dzdy);
  } else {
    out.dzdx = xMajor ? dz / dMajor : 0.0;
    out.dzdy = xMajor ? 0.0 : dz / dMajor;
  }
}

} // namespace detail

/// Sets up a line segment from clip-space vertices inside the clip volume, as llvmpipe's
/// lp_setup_line.c does (GL 4.6 §14.5): without multisampling a parallelogram that extends
/// round(width) pixels in the minor direction, whose ends are moved by half a pixel along the
/// major axis so that the diamond-exit rule decides whether each end pixel is drawn; with it
/// (DrawState::rectangularLines) the rectangle of rectangleCorners.
/// Its varyings' planes go to `planes`, which `out` points to (as setupTriangle's).
template <int N> [[gnu::noinline]] bool setupLine(const ClipVertex<N>& a, const ClipVertex<N>& b, const Viewport& vp,
                                                  const DrawState& state, bool /*d32f*/, std::uint32_t primitiveId,
                                                  SetupTriangle<N>& out, VaryingPlanes<N>& planes) {
  const ClipVertex<N>* v[2] = {&a, &b};
  float xw[2], yw[2], zw[2], invW[2];
  for (int i = 0; i < 2; ++i) {
    const WindowVertex w = toWindow(v[i]->position, vp);
    xw[i] = w.x, yw[i] = w.y, zw[i] = w.z, invW[i] = w.invW;
  }
  const float dx = xw[0] - xw[1], dy = yw[0] - yw[1];
  if (dx * dx + dy * dy == 0.0F) return false;
  const detail::LineEnds ends = detail::lineEnds(xw, yw);
  std::int64_t X[4], Y[4];
  if (state.rectangularLines) {
    detail::rectangleCorners(xw, yw, state.lineWidth, X, Y);
    if (!detail::lineQuad(X, Y, vp, out) || !detail::binLikeLlvmpipe(X, Y, out)) return false;
  } else {
    const std::int64_t halfWidth =
        static_cast<std::int64_t>(std::lround(std::max(1.0F, state.lineWidth))) * kFixedOne / 2;
    detail::lineCorners(xw, yw, ends, halfWidth, X, Y);
    if (!detail::lineQuad(X, Y, vp, out)) return false;
  }
  detail::lineInterpolation(a, b, xw, yw, zw, invW, ends.xMajor, state.rectangularLines, out, planes);
  out.primitiveId = primitiveId;
  out.frontFacing = true;
  return true;
}

} // namespace NPRT_ISA
} // namespace nprt::raster
