#pragma once
// Rasterization of one set-up triangle inside one screen tile (after llvmpipe's lp_rast_tri.c):
// 2x2 quads over the triangle's bounding box, coverage from the exact integer edge functions,
// perspective-correct varyings (GL 4.6 eq. 14.9), depth linear in window space, the depth test,
// the fragment shader on the quad, then colour (round to nearest), depth and primitive id.

#include "nprt/raster/framebuffer.hpp"
#include "nprt/raster/isa.hpp"
#include "nprt/raster/round.hpp"
#include "nprt/raster/setup.hpp"
#include "nprt/raster/shader.hpp"
#include "nprt/raster/trace.hpp"

#include <glm/common.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace nprt::raster {
inline namespace NPRT_ISA {

struct Tile {
  int x0, y0, x1, y1; ///< pixel bounds, x1 and y1 exclusive
};

/// Float in [0, 1] to unorm8, round to nearest (GL 4.6 §2.3.5.2).
inline std::uint8_t toUnorm8(float c) {
  const float x = std::clamp(c, 0.0F, 1.0F) * 255.0F; // NaN -> clamp keeps NaN -> cvtss2si gives INT_MIN
  return static_cast<std::uint8_t>(std::clamp(roundToInt(x), 0, 255));
}

inline bool depthPasses(DepthFunc f, bool d32f, std::uint32_t incoming, std::uint32_t stored) {
  if (f == DepthFunc::Always) return true;
  if (d32f) {
    float a, b;
    std::memcpy(&a, &incoming, 4);
    std::memcpy(&b, &stored, 4);
    return f == DepthFunc::Less ? a < b : a <= b;
  }
  return f == DepthFunc::Less ? incoming < stored : incoming <= stored;
}

inline std::uint32_t depthValue(bool d32f, double z) {
  z = std::clamp(z, 0.0, 1.0); // GL clamps window depth to the depth range before storing
  if (!d32f) return static_cast<std::uint32_t>(roundToInt64(z * 16777215.0));
  const float f = static_cast<float>(z);
  std::uint32_t bits;
  std::memcpy(&bits, &f, 4);
  return bits;
}

namespace detail {

/// What the stages computed for one 2x2 quad, lane by lane (lane = 2 dy + dx).
template <int N> struct QuadStages {
  std::uint8_t cover = 0, pass = 0, keep = 0; ///< lane masks: covered, depth test passed, written
  float l[3][4];                              ///< window-space barycentrics at the pixel centres
  double zd[4];                               ///< window depth, before conversion
  std::uint32_t zv[4], stored[4];             ///< the depth value to store, and the one stored before
  glm::vec4 out[4];                           ///< the fragment shader's colours
};

/// Coverage of the quad whose lower-left pixel has edge values E: the four edge functions' signs
/// at its pixels (exact in 64-bit integers); E then steps to the next quad in x.
template <int N> std::uint8_t quadCoverage(const SetupTriangle<N>& t, std::int64_t (&E)[4]) {
  std::uint8_t cover = 0xF;
  for (int e = 0; e < 4; ++e) {
    const std::int64_t a = E[e], b = a + t.edgeAt(e).stepX, c = a + t.edgeAt(e).stepY, d = c + t.edgeAt(e).stepX;
    cover &= static_cast<std::uint8_t>((a >= 0) | (b >= 0) << 1 | (c >= 0) << 2 | (d >= 0) << 3);
    E[e] += 2 * t.edgeAt(e).stepX;
  }
  return cover;
}

/// Barycentrics and depth at the four pixel centres (helper lanes too, for derivatives), with
/// gl_FragCoord.
template <int N> void quadPlanes(const SetupTriangle<N>& t, int qx, int qy, FragmentQuad<N>& q, QuadStages<N>& s) {
  for (int lane = 0; lane < 4; ++lane) {
    const float fx = static_cast<float>(qx + (lane & 1)) + 0.5F, fy = static_cast<float>(qy + (lane >> 1)) + 0.5F;
    const float dx = fx - t.x0, dy = fy - t.y0;
    s.l[1][lane] = t.b1x * dx + t.b1y * dy;
    s.l[2][lane] = t.b2x * dx + t.b2y * dy;
    s.l[0][lane] = 1.0F - s.l[1][lane] - s.l[2][lane];
    q.fragCoordX[lane] = fx;
    q.fragCoordY[lane] = fy;
    s.zd[lane] = t.z0 + t.dzdx * (double(fx) - t.x0) + t.dzdy * (double(fy) - t.y0);
    q.fragDepth[lane] = static_cast<float>(s.zd[lane]);
  }
}

/// The depth test of the covered lanes (s.pass), with each one's depth value and the stored one.
template <int N> void quadDepthTest(const Framebuffer& fb, const DrawState& state, int qx, int qy, QuadStages<N>& s) {
  const bool d32f = fb.depthFormat() == DepthFormat::D32F;
  const auto& depth = fb.depthStorage();
  s.pass = s.cover;
  for (int lane = 0; lane < 4; ++lane) {
    if (!(s.cover & (1u << lane))) continue;
    s.zv[lane] = depthValue(d32f, s.zd[lane]);
    s.stored[lane] = depth[fb.index(qx + (lane & 1), qy + (lane >> 1))];
    if (state.depthTest && !depthPasses(state.depthFunc, d32f, s.zv[lane], s.stored[lane]))
      s.pass &= static_cast<std::uint8_t>(~(1u << lane));
  }
}

/// Perspective-correct varyings: f = sum(l_i f_i / w_i) / sum(l_i / w_i) (GL 4.6 eq. 14.9),
/// written as f0 + w1 (f1 - f0) + w2 (f2 - f0) so that a constant varying stays exact.
template <int N> void quadVaryings(const SetupTriangle<N>& t, const QuadStages<N>& s, FragmentQuad<N>& q) {
  for (int lane = 0; lane < 4; ++lane) {
    const float p0 = s.l[0][lane] * t.invW[0], p1 = s.l[1][lane] * t.invW[1], p2 = s.l[2][lane] * t.invW[2];
    const float inv = 1.0F / (p0 + p1 + p2);
    const float w1 = p1 * inv, w2 = p2 * inv;
    for (int k = 0; k < N; ++k) q.varying[k][lane] = t.v0[k] + w1 * t.d1[k] + w2 * t.d2[k];
  }
}

/// The kept lanes written: depth, colour (blended, then rounded to unorm8) and primitive id.
template <int N> void writeQuad(Framebuffer& fb, const DrawState& state, const SetupTriangle<N>& t, int qx, int qy,
                                const QuadStages<N>& s) {
  auto& colour = fb.colours();
  auto& depth = fb.depthStorage();
  auto& prim = fb.primitiveIdStorage();
  for (int lane = 0; lane < 4; ++lane) {
    if (!(s.keep & (1u << lane))) continue;
    const std::size_t i = fb.index(qx + (lane & 1), qy + (lane >> 1));
    if (state.depthTest && state.depthWrite) depth[i] = s.zv[lane];
    if (state.colourWrite) {
      glm::vec4 c = s.out[lane];
      if (state.blend) {
        const Rgba8& d = colour[i];
        const float a = std::clamp(c.a, 0.0F, 1.0F);
        const glm::vec4 dst(d[0] / 255.0F, d[1] / 255.0F, d[2] / 255.0F, d[3] / 255.0F);
        c = glm::clamp(c, 0.0F, 1.0F) * a + dst * (1.0F - a);
      }
      colour[i] = {toUnorm8(c.r), toUnorm8(c.g), toUnorm8(c.b), toUnorm8(c.a)};
    }
    if (!prim.empty()) prim[i] = t.primitiveId;
  }
}

/// The trace's one record of a quad that holds its pixel (trace.hpp): the edge functions there,
/// and, where the pixel is covered, every stage's value at it and what the framebuffer holds after.
template <int N> void recordTrace(PixelTrace& trace, const SetupTriangle<N>& t, int qx, int qy,
                                  const FragmentQuad<N>& q, const QuadStages<N>& s, const Framebuffer& fb) {
  const int lane = (trace.y - qy) * 2 + (trace.x - qx);
  TracedFragment f;
  f.draw = trace.draws, f.primitiveId = t.primitiveId, f.frontFacing = t.frontFacing;
  for (int e = 0; e < 4; ++e) f.edge[e] = t.edgeAt(e).c + t.edgeAt(e).stepX * trace.x + t.edgeAt(e).stepY * trace.y;
  f.covered = (s.cover >> lane) & 1;
  if (f.covered) {
    f.barycentric = {s.l[0][lane], s.l[1][lane], s.l[2][lane]};
    const float p0 = s.l[0][lane] * t.invW[0], p1 = s.l[1][lane] * t.invW[1], p2 = s.l[2][lane] * t.invW[2];
    const float inv = 1.0F / (p0 + p1 + p2); // as quadVaryings weighs them
    f.perspective = {p0 * inv, p1 * inv, p2 * inv};
    for (int k = 0; k < N; ++k) f.varyings.push_back(q.varying[k][lane]);
    f.z = s.zd[lane], f.depth = s.zv[lane], f.stored = s.stored[lane];
    f.depthPass = (s.pass >> lane) & 1;
    f.shaded = s.out[lane];
    f.kept = (s.keep >> lane) & 1;
    f.written = fb.colours()[fb.index(trace.x, trace.y)];
  }
  trace.fragments.push_back(std::move(f));
}

} // namespace detail

/// Rasterizes one set-up triangle (or line parallelogram) inside `tile`, quad by quad: coverage,
/// barycentrics and depth, the depth test, varyings, the fragment shader, the write.
/// kTrace: the tile is the one pixel of `trace`; its quad is recorded (detail::recordTrace) and
/// run through every stage even where no lane passes the depth test, so that the trace lists
/// every primitive over the pixel. The normal path compiles without a trace of it.
template <class Shader, bool kTrace = false>
void rasterizeTriangle(const SetupTriangle<Shader::kVaryings>& t, const Tile& tile, const DrawState& state,
                       const Shader& shader, Framebuffer& fb, PixelTrace* trace = nullptr) {
  constexpr int N = Shader::kVaryings;
  const int x0 = std::max(t.minX, tile.x0), x1 = std::min(t.maxX + 1, tile.x1);
  const int y0 = std::max(t.minY, tile.y0), y1 = std::min(t.maxY + 1, tile.y1);
  if (x0 >= x1 || y0 >= y1) return;
  const int qx0 = x0 & ~1, qy0 = y0 & ~1;

  FragmentQuad<N> q;
  for (int lane = 0; lane < 4; ++lane) q.primitiveId[lane] = t.primitiveId, q.frontFacing[lane] = t.frontFacing;
  detail::QuadStages<N> s;
  // Edge functions stepped exactly in 64-bit integers: at the quad's lower-left pixel, plus one
  // step in x and/or y for the other lanes.
  std::int64_t rowE[4];
  for (int e = 0; e < 4; ++e) rowE[e] = t.edgeAt(e).c + t.edgeAt(e).stepX * qx0 + t.edgeAt(e).stepY * qy0;
  for (int qy = qy0; qy < y1; qy += 2) {
    // Lanes outside the clipped box (tile, viewport, bounding box) are never covered.
    const std::uint8_t rowMask = static_cast<std::uint8_t>((qy >= y0 ? 0x3 : 0) | (qy + 1 < y1 ? 0xC : 0));
    std::int64_t E[4] = {rowE[0], rowE[1], rowE[2], rowE[3]};
    for (int qx = qx0; qx < x1; qx += 2) {
      const std::uint8_t colMask = static_cast<std::uint8_t>((qx >= x0 ? 0x5 : 0) | (qx + 1 < x1 ? 0xA : 0));
      s.cover = detail::quadCoverage(t, E) & rowMask & colMask;
      if (!s.cover) { // traced: the one-pixel tile leaves only its pixel's lane
        if constexpr (kTrace) detail::recordTrace(*trace, t, qx, qy, q, s, fb);
        continue;
      }
      detail::quadPlanes(t, qx, qy, q, s);
      detail::quadDepthTest(fb, state, qx, qy, s);
      if (!s.pass && !Shader::kMayDiscard && !kTrace) continue;
      detail::quadVaryings(t, s, q);
      q.coverage = s.cover;
      s.keep = shader.fragment(q, s.out) & s.pass;
      detail::writeQuad(fb, state, t, qx, qy, s);
      if constexpr (kTrace) detail::recordTrace(*trace, t, qx, qy, q, s, fb);
    }
    for (int e = 0; e < 4; ++e) rowE[e] += 2 * t.edgeAt(e).stepY;
  }
}

} // namespace NPRT_ISA
} // namespace nprt::raster
