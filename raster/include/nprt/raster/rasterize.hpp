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
#include <type_traits>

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

struct NoTrace {};

/// kTrace: the tile is the one pixel of `trace`; every quad lane there is recorded (trace.hpp),
/// and a quad that no lane passes the depth test in still runs (its fragment shaded, nothing
/// written), so that the trace lists every primitive over the pixel. The normal path compiles
/// without a trace of it.
template <class Shader, bool kTrace = false>
void rasterizeTriangle(const SetupTriangle<Shader::kVaryings>& t, const Tile& tile, const DrawState& state,
                       const Shader& shader, Framebuffer& fb, PixelTrace* trace = nullptr) {
  constexpr int N = Shader::kVaryings;
  const bool d32f = fb.depthFormat() == DepthFormat::D32F;
  const int x0 = std::max(t.minX, tile.x0), x1 = std::min(t.maxX + 1, tile.x1);
  const int y0 = std::max(t.minY, tile.y0), y1 = std::min(t.maxY + 1, tile.y1);
  if (x0 >= x1 || y0 >= y1) return;
  const int qx0 = x0 & ~1, qy0 = y0 & ~1;
  auto& colour = fb.colours();
  auto& depth = fb.depthStorage();
  auto& prim = fb.primitiveIdStorage();
  const bool writePrim = !prim.empty();

  FragmentQuad<N> q;
  for (int lane = 0; lane < 4; ++lane) q.primitiveId[lane] = t.primitiveId, q.frontFacing[lane] = t.frontFacing;
  // Edge functions stepped exactly in 64-bit integers: at the quad's lower-left pixel, plus one
  // step in x and/or y for the other lanes.
  std::int64_t rowE[4];
  for (int e = 0; e < 4; ++e) rowE[e] = t.edgeAt(e).c + t.edgeAt(e).stepX * qx0 + t.edgeAt(e).stepY * qy0;
  for (int qy = qy0; qy < y1; qy += 2) {
    // Lanes outside the clipped box (tile, viewport, bounding box) are never covered.
    const std::uint8_t rowMask = static_cast<std::uint8_t>((qy >= y0 ? 0x3 : 0) | (qy + 1 < y1 ? 0xC : 0));
    std::int64_t E[4] = {rowE[0], rowE[1], rowE[2], rowE[3]};
    for (int qx = qx0; qx < x1; qx += 2) {
      std::uint8_t cover = 0xF;
      for (int e = 0; e < 4; ++e) {
        const std::int64_t a = E[e], b = a + t.edgeAt(e).stepX, c = a + t.edgeAt(e).stepY, d = c + t.edgeAt(e).stepX;
        cover &= static_cast<std::uint8_t>((a >= 0) | (b >= 0) << 1 | (c >= 0) << 2 | (d >= 0) << 3);
        E[e] += 2 * t.edgeAt(e).stepX;
      }
      const std::uint8_t colMask = static_cast<std::uint8_t>((qx >= x0 ? 0x5 : 0) | (qx + 1 < x1 ? 0xA : 0));
      cover &= rowMask & colMask;
      [[maybe_unused]] int traced = -1;                                       // the traced pixel's lane
      [[maybe_unused]] std::conditional_t<kTrace, TracedFragment, NoTrace> f; // nothing to build without a trace
      if constexpr (kTrace) {
        traced = (trace->y - qy) * 2 + (trace->x - qx);
        f.draw = trace->draws, f.primitiveId = t.primitiveId, f.frontFacing = t.frontFacing;
        for (int e = 0; e < 4; ++e)
          f.edge[e] = t.edgeAt(e).c + t.edgeAt(e).stepX * trace->x + t.edgeAt(e).stepY * trace->y;
        f.covered = (cover >> traced) & 1;
        if (!f.covered) trace->fragments.push_back(f);
      }
      if (!cover) continue;

      // Barycentrics at the four pixel centres (helper lanes too, for derivatives).
      float l[3][4];
      double zd[4];
      for (int lane = 0; lane < 4; ++lane) {
        const float fx = static_cast<float>(qx + (lane & 1)) + 0.5F, fy = static_cast<float>(qy + (lane >> 1)) + 0.5F;
        const float dx = fx - t.x0, dy = fy - t.y0;
        l[1][lane] = t.b1x * dx + t.b1y * dy;
        l[2][lane] = t.b2x * dx + t.b2y * dy;
        l[0][lane] = 1.0F - l[1][lane] - l[2][lane];
        q.fragCoordX[lane] = fx;
        q.fragCoordY[lane] = fy;
        zd[lane] = t.z0 + t.dzdx * (double(fx) - t.x0) + t.dzdy * (double(fy) - t.y0);
        q.fragDepth[lane] = static_cast<float>(zd[lane]);
      }
      std::uint8_t pass = cover;
      std::uint32_t zv[4];
      for (int lane = 0; lane < 4; ++lane) {
        if (!(cover & (1u << lane))) continue;
        zv[lane] = depthValue(d32f, zd[lane]);
        if (state.depthTest) {
          const std::size_t i = fb.index(qx + (lane & 1), qy + (lane >> 1));
          if (!depthPasses(state.depthFunc, d32f, zv[lane], depth[i])) pass &= static_cast<std::uint8_t>(~(1u << lane));
        }
      }
      // Traced: run on, so that the trace lists a primitive that fails the depth test everywhere too.
      if (!pass && !Shader::kMayDiscard && !kTrace) continue;

      // Perspective-correct varyings: f = sum(l_i f_i / w_i) / sum(l_i / w_i) (GL 4.6 eq. 14.9),
      // written as f0 + w1 (f1 - f0) + w2 (f2 - f0) so that a constant varying stays exact.
      for (int lane = 0; lane < 4; ++lane) {
        const float p0 = l[0][lane] * t.invW[0], p1 = l[1][lane] * t.invW[1], p2 = l[2][lane] * t.invW[2];
        const float inv = 1.0F / (p0 + p1 + p2);
        const float w1 = p1 * inv, w2 = p2 * inv;
        for (int k = 0; k < N; ++k) q.varying[k][lane] = t.v0[k] + w1 * t.d1[k] + w2 * t.d2[k];
      }
      q.coverage = cover;
      glm::vec4 out[4];
      const std::uint8_t keep = shader.fragment(q, out) & pass;
      if constexpr (kTrace) {
        const int lane = traced;
        const float p0 = l[0][lane] * t.invW[0], p1 = l[1][lane] * t.invW[1], p2 = l[2][lane] * t.invW[2];
        const float inv = 1.0F / (p0 + p1 + p2);
        f.barycentric = {l[0][lane], l[1][lane], l[2][lane]};
        f.perspective = {p0 * inv, p1 * inv, p2 * inv};
        for (int k = 0; k < N; ++k) f.varyings.push_back(q.varying[k][lane]);
        f.z = zd[lane], f.depth = zv[lane], f.stored = depth[fb.index(trace->x, trace->y)];
        f.depthPass = (pass >> lane) & 1;
        f.shaded = out[lane];
        f.kept = (keep >> lane) & 1;
      }
      for (int lane = 0; lane < 4; ++lane) {
        if (!(keep & (1u << lane))) continue;
        const std::size_t i = fb.index(qx + (lane & 1), qy + (lane >> 1));
        if (state.depthTest && state.depthWrite) depth[i] = zv[lane];
        if (state.colourWrite) {
          glm::vec4 c = out[lane];
          if (state.blend) {
            const Rgba8& d = colour[i];
            const float a = std::clamp(c.a, 0.0F, 1.0F);
            const glm::vec4 dst(d[0] / 255.0F, d[1] / 255.0F, d[2] / 255.0F, d[3] / 255.0F);
            c = glm::clamp(c, 0.0F, 1.0F) * a + dst * (1.0F - a);
          }
          colour[i] = {toUnorm8(c.r), toUnorm8(c.g), toUnorm8(c.b), toUnorm8(c.a)};
        }
        if (writePrim) prim[i] = t.primitiveId;
      }
      if constexpr (kTrace) {
        f.written = colour[fb.index(trace->x, trace->y)];
        trace->fragments.push_back(std::move(f));
      }
    }
    for (int e = 0; e < 4; ++e) rowE[e] += 2 * t.edgeAt(e).stepY;
  }
}

} // namespace NPRT_ISA
} // namespace nprt::raster
