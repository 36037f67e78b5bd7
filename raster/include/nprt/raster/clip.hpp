#pragma once
// Clipping in clip space (GL 4.6 §13.7): a real clip against the near and far planes
// (-w <= z <= w), against w >= kMinW (so that no vertex divides by zero or flips sign), and against
// a guard band for x and y, far outside the viewport, that keeps window coordinates inside the
// fixed-point budget of setup.hpp. Inside the guard band nothing is clipped in x and y, as in
// llvmpipe, so the edges a user sees are never moved by a clip.
// New vertices interpolate position and varyings linearly in clip space, always from the inside
// vertex towards the outside one, so that two triangles sharing a clipped edge get bit-identical
// new vertices (watertight after clipping).

#include "nprt/raster/isa.hpp"
#include "nprt/raster/lanes.hpp"

#include <glm/vec4.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace nprt::raster {
inline namespace NPRT_ISA {

template <int N> struct ClipVertex {
  glm::vec4 position;
  std::array<float, (N > 0 ? N : 1)> varying;
};

/// NDC half-extent of the guard band for a viewport extent: window coordinates stay within
/// +-kGuardPixels of the viewport's centre.
inline constexpr float kGuardPixels = 8192.0F;
inline constexpr float kMinW = 1e-6F;

struct ClipPlanes {
  float guardX, guardY; // NDC half-extents of the guard band

  static ClipPlanes forViewport(int width, int height) {
    return {kGuardPixels / (0.5F * static_cast<float>(width)), kGuardPixels / (0.5F * static_cast<float>(height))};
  }
  static constexpr int kCount = 7;
  /// Signed distance to plane p (inside >= 0), of a position's lanes (F: float, or a lane type's
  /// Float, lanes.hpp).
  template <class F> F distance(int p, F x, F y, F z, F w) const {
    switch (p) {
    case 0: return z + w; // near
    case 1: return w - z; // far
    case 2: return w - F(kMinW);
    case 3: return F(guardX) * w - x;
    case 4: return F(guardX) * w + x;
    case 5: return F(guardY) * w - y;
    default: return F(guardY) * w + y;
    }
  }
  float distance(int p, const glm::vec4& c) const { return distance(p, c.x, c.y, c.z, c.w); }
  /// Bit p set when a lane's position is outside plane p; NaN coordinates count as outside every
  /// plane.
  template <class L>
  typename L::UInt outcodes(typename L::Float x, typename L::Float y, typename L::Float z, typename L::Float w) const {
    typename L::UInt code = 0u;
    for (int p = 0; p < kCount; ++p)
      code = code | L::bitWhere(!(distance(p, x, y, z, w) >= typename L::Float(0.0F)), 1u << p);
    return code;
  }
  std::uint32_t outcode(const glm::vec4& c) const { return outcodes<Lanes<1>>(c.x, c.y, c.z, c.w); }
};

/// The vertex where the segment from -> to crosses plane p (df >= 0 > dt are their distances), in
/// double, then put exactly on the plane: with huge coordinates t loses the digits that say where
/// the crossing is, and a vertex off its plane would move a visible edge.
template <int N> ClipVertex<N> interpolate(const ClipVertex<N>& from, const ClipVertex<N>& to, int p, float df,
                                           float dt, const ClipPlanes& planes) {
  const double t = static_cast<double>(df) / (static_cast<double>(df) - static_cast<double>(dt));
  ClipVertex<N> n;
  for (int c = 0; c < 4; ++c)
    n.position[c] = static_cast<float>(from.position[c] + t * (static_cast<double>(to.position[c]) - from.position[c]));
  for (int k = 0; k < N; ++k)
    n.varying[k] = static_cast<float>(from.varying[k] + t * (static_cast<double>(to.varying[k]) - from.varying[k]));
  glm::vec4& c = n.position;
  switch (p) {
  case 0: c.z = -c.w; break;
  case 1: c.z = c.w; break;
  case 2: c.w = kMinW; break;
  case 3: c.x = planes.guardX * c.w; break;
  case 4: c.x = -planes.guardX * c.w; break;
  case 5: c.y = planes.guardY * c.w; break;
  default: c.y = -planes.guardY * c.w; break;
  }
  return n;
}

/// A convex polygon of at most 3 + kCount vertices.
template <int N> struct ClipPolygon {
  std::array<ClipVertex<N>, 3 + ClipPlanes::kCount> v;
  int count = 0;
};

/// Sutherland-Hodgman against the planes in `mask`. Returns the polygon (count < 3: nothing left).
template <int N> ClipPolygon<N> clipTriangle(const ClipVertex<N>& a, const ClipVertex<N>& b, const ClipVertex<N>& c,
                                             std::uint32_t mask, const ClipPlanes& planes) {
  ClipPolygon<N> in, out;
  in.v[0] = a, in.v[1] = b, in.v[2] = c, in.count = 3;
  for (int p = 0; p < ClipPlanes::kCount && in.count >= 3; ++p) {
    if (!(mask & (1u << p))) continue;
    out.count = 0;
    for (int i = 0; i < in.count; ++i) {
      const ClipVertex<N>& s = in.v[i];
      const ClipVertex<N>& e = in.v[(i + 1) % in.count];
      const float ds = planes.distance(p, s.position), de = planes.distance(p, e.position);
      const bool sIn = ds >= 0.0F, eIn = de >= 0.0F;
      if (sIn) out.v[out.count++] = s;
      if (sIn != eIn && std::isfinite(ds) && std::isfinite(de)) {
        // From the inside vertex to the outside one (see the header comment).
        const ClipVertex<N>& from = sIn ? s : e;
        const ClipVertex<N>& to = sIn ? e : s;
        ClipVertex<N>& n = out.v[out.count++];
        n = interpolate(from, to, p, sIn ? ds : de, sIn ? de : ds, planes);
      }
    }
    std::swap(in, out);
  }
  return in;
}

/// Clips a segment against the planes in `mask` (Liang-Barsky in clip space, GL 4.6 §13.7);
/// false when nothing is left. New ends interpolate linearly from the inside end, as for triangles.
template <int N> bool clipLine(ClipVertex<N>& a, ClipVertex<N>& b, std::uint32_t mask, const ClipPlanes& planes) {
  float t0 = 0.0F, t1 = 1.0F;
  for (int p = 0; p < ClipPlanes::kCount; ++p) {
    if (!(mask & (1u << p))) continue;
    const float da = planes.distance(p, a.position), db = planes.distance(p, b.position);
    if (!std::isfinite(da) || !std::isfinite(db)) return false;
    if (da < 0.0F && db < 0.0F) return false;
    if (da < 0.0F)
      t0 = std::max(t0, da / (da - db));
    else if (db < 0.0F)
      t1 = std::min(t1, da / (da - db));
  }
  if (t0 > t1) return false;
  const ClipVertex<N> a0 = a, b0 = b;
  auto lerp = [](const ClipVertex<N>& x, const ClipVertex<N>& y, float t) {
    ClipVertex<N> r;
    r.position = x.position + t * (y.position - x.position);
    for (int k = 0; k < N; ++k) r.varying[k] = x.varying[k] + t * (y.varying[k] - x.varying[k]);
    return r;
  };
  if (t0 > 0.0F) a = lerp(b0, a0, 1.0F - t0); // from the inside end b towards a
  if (t1 < 1.0F) b = lerp(a0, b0, t1);
  return true;
}

} // namespace NPRT_ISA
} // namespace nprt::raster
