#pragma once
// Rasterization of one set-up triangle inside one screen tile (after llvmpipe's lp_rast_tri.c):
// 2x2 quads over the triangle's bounding box, coverage from the exact integer edge functions,
// perspective-correct varyings (GL 4.6 eq. 14.9), depth linear in window space, the depth test,
// the fragment shader on the quad, then colour (round to nearest), depth and primitive id.

#include "nprt/raster/framebuffer.hpp"
#include "nprt/raster/interpolate.hpp"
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
  if (!d32f) return static_cast<std::uint32_t>(roundToInt64(z * kD24Max));
  const float f = static_cast<float>(z);
  std::uint32_t bits;
  std::memcpy(&bits, &f, 4);
  return bits;
}

/// One 2x2 quad's state through the steps of rasterizeTriangle, lane = 2 * (y - qy) + (x - qx).
template <int N> struct QuadSteps {
  int qx = 0, qy = 0;                ///< the quad's lower-left pixel
  std::uint8_t cover = 0;            ///< lanes inside the primitive (and the clipped box)
  std::uint8_t pass = 0;             ///< covered lanes that pass the depth test
  std::uint8_t keep = 0;             ///< passed lanes the shader did not discard: written
  float l[3][4];                     ///< window-space barycentrics at the pixel centres
  double z[4];                       ///< window-space depth
  std::uint32_t depth[4], stored[4]; ///< the depth-buffer value, and the one tested against
  glm::vec4 out[4];                  ///< gl_FragColor
  std::size_t index(const Framebuffer& fb, int lane) const { return fb.index(qx + (lane & 1), qy + (lane >> 1)); }
};

/// The steps below are inlined into rasterizeTriangle's quad loop, whose layout they keep (a
/// call per quad would cost the pencil style's lines measurably).
#define NPRT_STEP [[gnu::always_inline]] inline

/// Coverage: the four edge functions at the quad's lanes, E[e] at the lower-left one, then stepped
/// to the next quad in x. Exact (64-bit integers), as llvmpipe's lp_rast_tri.c.
template <int N> NPRT_STEP std::uint8_t quadCoverage(const SetupTriangle<N>& t, std::int64_t (&E)[4]) {
  std::uint8_t cover = 0xF;
  for (int e = 0; e < 4; ++e) {
    const std::int64_t a = E[e], b = a + t.edgeAt(e).stepX, c = a + t.edgeAt(e).stepY, d = c + t.edgeAt(e).stepX;
    cover &= static_cast<std::uint8_t>((a >= 0) | (b >= 0) << 1 | (c >= 0) << 2 | (d >= 0) << 3);
    E[e] += 2 * t.edgeAt(e).stepX;
  }
  return cover;
}

/// Barycentrics at the four pixel centres (helper lanes too, for derivatives), depth at the
/// state's sample (the centre, without multisampling).
template <int N>
NPRT_STEP void quadInterpolate(const SetupTriangle<N>& t, const DrawState& state, QuadSteps<N>& s, FragmentQuad<N>& q) {
  for (int lane = 0; lane < 4; ++lane) {
    const float fx = static_cast<float>(s.qx + (lane & 1)) + 0.5F, fy = static_cast<float>(s.qy + (lane >> 1)) + 0.5F;
    const float dx = fx - t.x0, dy = fy - t.y0;
    s.l[1][lane] = t.b1x * dx + t.b1y * dy;
    s.l[2][lane] = t.b2x * dx + t.b2y * dy;
    s.l[0][lane] = 1.0F - s.l[1][lane] - s.l[2][lane];
    q.fragCoordX[lane] = fx;
    q.fragCoordY[lane] = fy;
    const float zx = static_cast<float>(s.qx + (lane & 1)) + state.sampleFx();
    const float zy = static_cast<float>(s.qy + (lane >> 1)) + state.sampleFy();
    s.z[lane] = t.z0 + t.dzdx * (double(zx) - t.x0) + t.dzdy * (double(zy) - t.y0);
    q.fragDepth[lane] = static_cast<float>(s.z[lane]);
  }
}

/// The depth test of the covered lanes (GL 4.6 §17.3.4): sets s.pass.
template <int N>
NPRT_STEP void quadDepthTest(QuadSteps<N>& s, const DrawState& state, bool d32f, const Framebuffer& fb) {
  s.pass = s.cover;
  for (int lane = 0; lane < 4; ++lane) {
    if (!(s.cover & (1u << lane))) continue;
    s.depth[lane] = depthValue(d32f, s.z[lane]);
    s.stored[lane] = fb.depthStorage()[s.index(fb, lane)];
    if (state.depthTest && !depthPasses(state.depthFunc, d32f, s.depth[lane], s.stored[lane]))
      s.pass &= static_cast<std::uint8_t>(~(1u << lane));
  }
}

/// The perspective-correct weights of lane: (w0, w1, w2) = (l_i / w_i) / sum(l_j / w_j).
template <int N> NPRT_STEP glm::vec3 perspectiveWeights(const SetupTriangle<N>& t, const QuadSteps<N>& s, int lane) {
  const float p0 = s.l[0][lane] * t.invW[0], p1 = s.l[1][lane] * t.invW[1], p2 = s.l[2][lane] * t.invW[2];
  const float inv = 1.0F / (p0 + p1 + p2);
  return {p0 * inv, p1 * inv, p2 * inv};
}

/// Perspective-correct varyings of the quad's lanes: interpolate.hpp's, one lane at a time (which
/// also makes their built-ins again, the same bits as quadInterpolate's).
template <int N> NPRT_STEP void quadVaryings(const SetupTriangle<N>& t, const QuadSteps<N>& s, FragmentQuad<N>& q) {
  const VaryingPlanes<N>& v = t.planes(); // never deferred here (draw.hpp)
  for (int lane = 0; lane < 4; ++lane)
    detail::interpolateLane<false, 0, true>(t, v, s.qx + (lane & 1), s.qy + (lane >> 1), q, lane);
}

/// Per-fragment operations on the kept lanes: depth write, blending, colour (round to nearest),
/// primitive id.
template <int N>
NPRT_STEP void quadWrite(const QuadSteps<N>& s, const DrawState& state, std::uint32_t primitiveId, Framebuffer& fb) {
  const Framebuffer::Pixels px = fb.pixels();
  Rgba8* const colour = px.colour;
  for (int lane = 0; lane < 4; ++lane) {
    if (!(s.keep & (1u << lane))) continue;
    const std::size_t i = s.index(fb, lane);
    if (state.depthTest && state.depthWrite) px.depth[i] = s.depth[lane];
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
    if (px.primitiveId) px.primitiveId[i] = primitiveId;
  }
}

#undef NPRT_STEP

/// The pixel trace's one recording point: the traced lane of a quad after every step it reached.
template <bool kVaryings, int N> void traceQuad(PixelTrace& trace, const SetupTriangle<N>& t, const QuadSteps<N>& s,
                                                const FragmentQuad<N>& q, const Framebuffer& fb) {
  const int lane = (trace.y - s.qy) * 2 + (trace.x - s.qx);
  TracedFragment f;
  f.draw = trace.draws, f.primitiveId = t.primitiveId, f.frontFacing = t.frontFacing;
  for (int e = 0; e < 4; ++e) f.edge[e] = t.edgeAt(e).c + t.edgeAt(e).stepX * trace.x + t.edgeAt(e).stepY * trace.y;
  f.covered = (s.cover >> lane) & 1;
  if (f.covered) {
    const glm::vec3 w = perspectiveWeights(t, s, lane);
    f.barycentric = {s.l[0][lane], s.l[1][lane], s.l[2][lane]};
    f.perspective = {w[0], w[1], w[2]};
    if constexpr (kVaryings) // a shader that reads none may leave them unmade (shader.hpp, readsVaryings)
      for (int k = 0; k < N; ++k) f.varyings.push_back(q.varying[k][lane]);
    f.z = s.z[lane], f.depth = s.depth[lane], f.stored = s.stored[lane];
    f.depthPass = (s.pass >> lane) & 1;
    f.shaded = s.out[lane];
    f.kept = (s.keep >> lane) & 1;
    f.written = fb.colours()[fb.index(trace.x, trace.y)];
  }
  trace.fragments.push_back(std::move(f));
}

/// Rasterizes t inside tile: for each 2x2 quad of its clipped bounding box, coverage, then for a
/// covered quad interpolation, the depth test, varyings, the fragment shader and the writes.
/// kTrace: the tile is the one pixel of `trace`, recorded by traceQuad; a quad that no lane passes
/// the depth test in still runs (its fragment shaded, nothing written), so that the trace lists
/// every primitive over the pixel. The normal path compiles without a trace of it.
template <class Shader, bool kTrace = false>
void rasterizeTriangle(const SetupTriangle<Shader::kVaryings>& t, const Tile& tile, const DrawState& state,
                       const Shader& shader, Framebuffer& fb, PixelTrace* trace = nullptr) {
  constexpr int N = Shader::kVaryings;
  const bool d32f = fb.depthFormat() == DepthFormat::D32F;
  const int x0 = std::max(t.minX, tile.x0), x1 = std::min(t.maxX + 1, tile.x1);
  const int y0 = std::max(t.minY, tile.y0), y1 = std::min(t.maxY + 1, tile.y1);
  if (x0 >= x1 || y0 >= y1) return;
  const int qx0 = x0 & ~1, qy0 = y0 & ~1;

  FragmentQuad<N> q;
  for (int lane = 0; lane < 4; ++lane) q.primitiveId[lane] = t.primitiveId, q.frontFacing[lane] = t.frontFacing;
  if constexpr (shaderDerivatives<Shader>()) // the derivatives not formed read as 0
    for (int k = 0; k < derivativesFrom<Shader>(); ++k)
      for (int lane = 0; lane < 4; ++lane) q.dVdx[k][lane] = q.dVdy[k][lane] = 0.0F;
  // Edge functions at the quad's lower-left pixel, stepped exactly in 64-bit integers.
  std::int64_t rowE[4];
  for (int e = 0; e < 4; ++e) {
    const Edge& g = t.edgeAt(e);
    rowE[e] = g.c + sampleOffset(g, state) + g.stepX * qx0 + g.stepY * qy0;
  }
  for (int qy = qy0; qy < y1; qy += 2) {
    // Lanes outside the clipped box (tile, viewport, bounding box) are never covered.
    const std::uint8_t rowMask = static_cast<std::uint8_t>((qy >= y0 ? 0x3 : 0) | (qy + 1 < y1 ? 0xC : 0));
    std::int64_t E[4] = {rowE[0], rowE[1], rowE[2], rowE[3]};
    for (int qx = qx0; qx < x1; qx += 2) {
      QuadSteps<N> s;
      s.qx = qx, s.qy = qy;
      const std::uint8_t colMask = static_cast<std::uint8_t>((qx >= x0 ? 0x5 : 0) | (qx + 1 < x1 ? 0xA : 0));
      s.cover = quadCoverage(t, E) & rowMask & colMask;
      if (s.cover) {
        quadInterpolate(t, state, s, q);
        quadDepthTest(s, state, d32f, fb);
        if (s.pass || Shader::kMayDiscard || kTrace) {
          quadVaryings(t, s, q);
          if constexpr (shaderDerivatives<Shader>()) quadDerivatives(q, derivativesFrom<Shader>());
          q.coverage = s.cover;
          s.keep = shader.fragment(q, s.out) & s.pass;
          quadWrite(s, state, t.primitiveId, fb);
        }
      }
      if constexpr (kTrace) traceQuad<readsVaryings<Shader>()>(*trace, t, s, q, fb);
    }
    for (int e = 0; e < 4; ++e) rowE[e] += 2 * t.edgeAt(e).stepY;
  }
}

} // namespace NPRT_ISA
} // namespace nprt::raster
