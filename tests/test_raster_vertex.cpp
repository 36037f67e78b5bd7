// The vertex stage's fixed-function part (vertex.hpp, storeVertices: one template over the lane
// type) at both widths, 8 and 1, compiled here for AVX2 as the CPU backend's second build is
// (isa.hpp), against the formulas of GL-RULES.md written out in this file: the outcode (bit p
// where !(distance to plane p >= 0)), the window position (1/w once, x (1/w) (w/2) + (x + w/2)
// with the multiply-add fused, z likewise with 1/2, 1/2) and its snap ((x - 1/2) 256 rounded to
// nearest even), for clip-space positions of every kind (inside the view volume, on and across
// each clip plane, behind the eye, w at and below kMinW, out to and past the guard band, huge,
// NaN and infinite): the same outcode bits, the same projected bits (everywhere, not only where
// the outcode is 0), and the vertices stored with their first K varyings, the rest left as they
// were. (A projection with a NaN is compared by its snapped integers only where the outcode is not
// 0: setup never reads it.)

#include "nprt/core/random.hpp"
#include "nprt/raster/state.hpp"

#include <glm/glm.hpp>

#include <catch2/catch.hpp>

#include <immintrin.h>

// Every header whose code must stay baseline first (isa.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define NPRT_BUILD_AVX2 1
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#include "nprt/raster/vertex.hpp"
namespace {
using nprt::raster::ClipPlanes, nprt::raster::ClipVertex, nprt::raster::ProjectedVertex, nprt::raster::Viewport;
// Both widths, compiled for AVX2 here (the CPU backend's AVX2 build runs both: width 1 for a
// draw's last vertices).
void wide(const nprt::raster::VertexLanes<5>& in, const ClipPlanes& planes, const Viewport& vp, ClipVertex<5>* v,
          ProjectedVertex* p, std::uint32_t* o) {
  nprt::raster::detail::storeVertices<nprt::raster::Lanes<8>, 3>(in, planes, vp, v, p, o);
}
void one(const nprt::raster::VertexLanes<5, 1>& in, const ClipPlanes& planes, const Viewport& vp, ClipVertex<5>* v,
         ProjectedVertex* p, std::uint32_t* o) {
  nprt::raster::detail::storeVertices<nprt::raster::Lanes<1>, 3>(in, planes, vp, v, p, o);
}
float fma(float a, float b, float c) { return nprt::raster::fusedMultiplyAdd(a, b, c); }
} // namespace
#pragma GCC pop_options
#define NPRT_TEST_WIDE_VERTEX 1
#endif

#if defined(NPRT_TEST_WIDE_VERTEX)
using namespace nprt;
using namespace nprt::raster;

namespace {
/// A clip-space coordinate of one of the kinds above, relative to w (and the guard band g).
float coordinate(SplitMix64& rng, float w, float g) {
  switch (rng.next() % 10) {
  case 0: return w;      // on a plane
  case 1: return -w;     // on the opposite one
  case 2: return g * w;  // on the guard band
  case 3: return -g * w; // on its other side
  case 4: return std::nextafter(g * w, std::numeric_limits<float>::infinity());
  case 5: return static_cast<float>(rng.uniform(-1e30, 1e30));
  case 6: return std::numeric_limits<float>::quiet_NaN();
  case 7: return rng.next() % 2 ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity();
  default: return static_cast<float>(rng.uniform(-2.0, 2.0)) * w;
  }
}
float wOf(SplitMix64& rng) {
  switch (rng.next() % 8) {
  case 0: return kMinW;
  case 1: return std::nextafter(kMinW, 0.0F);
  case 2: return -static_cast<float>(rng.uniform(0.0, 10.0));
  case 3: return 0.0F;
  case 4: return static_cast<float>(rng.uniform(0.0, 1e-5));
  default: return static_cast<float>(rng.uniform(0.1, 100.0));
  }
}
bool sameBits(const void* a, const void* b, std::size_t n) { return std::memcmp(a, b, n) == 0; }

/// The formulas: outcode, window position and snapped position of c.
std::uint32_t expectedOutcode(const ClipPlanes& g, const glm::vec4& c) {
  const float d[7] = {
      c.z + c.w,           c.w - c.z, c.w - kMinW, g.guardX * c.w - c.x, g.guardX * c.w + c.x, g.guardY * c.w - c.y,
      g.guardY * c.w + c.y};
  std::uint32_t code = 0;
  for (int k = 0; k < 7; ++k)
    if (!(d[k] >= 0.0F)) code |= 1u << k;
  return code;
}
ProjectedVertex expectedProjection(const glm::vec4& c, const Viewport& vp) {
  const float sx = 0.5F * static_cast<float>(vp.width), tx = static_cast<float>(vp.x) + sx;
  const float sy = 0.5F * static_cast<float>(vp.height), ty = static_cast<float>(vp.y) + sy;
  const float invW = 1.0F / c.w;
  ProjectedVertex p;
  p.w = {fma(c.x * invW, sx, tx), fma(c.y * invW, sy, ty), fma(c.z * invW, 0.5F, 0.5F), invW};
  p.X = static_cast<std::int32_t>(std::nearbyint((p.w.x - 0.5F) * 256.0F));
  p.Y = static_cast<std::int32_t>(std::nearbyint((p.w.y - 0.5F) * 256.0F));
  return p;
}

/// Lane l's outputs against the formulas.
void requireExpected(const glm::vec4& c, const float (&varyings)[5], const ClipPlanes& planes, const Viewport& vp,
                     std::uint32_t o, const ProjectedVertex& p, const ClipVertex<5>& v, float sentinel) {
  REQUIRE(o == expectedOutcode(planes, c));
  const ProjectedVertex q = expectedProjection(c, vp);
  // Float bits wherever no NaN is made (which NaN an operation returns of two depends on the
  // operands' order, the compiler's choice for a commutative one), and where setup reads them
  // (outcode 0) always; the snapped integers where the outcode is 0 (elsewhere cvtss2si's
  // "integer indefinite" for a NaN or an overflow, which nearbyint does not give).
  if (o == 0 || !(std::isnan(q.w.x) || std::isnan(q.w.y) || std::isnan(q.w.z) || std::isnan(q.w.invW)))
    REQUIRE(sameBits(&p.w, &q.w, sizeof q.w));
  if (o == 0) {
    REQUIRE(p.X == q.X);
    REQUIRE(p.Y == q.Y);
  }
  REQUIRE(sameBits(&v.position, &c, sizeof c));
  for (int k = 0; k < 3; ++k) REQUIRE(sameBits(&v.varying[k], &varyings[k], sizeof(float)));
  for (int k = 3; k < 5; ++k) REQUIRE(v.varying[k] == sentinel);
}
} // namespace

TEST_CASE("Vertex stage at every lane width: the formulas' outcodes, projections and vertices", "[raster][simd]") {
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
    WARN("no AVX2 and FMA here: the AVX2 build's vertex stage does not run on this CPU, nothing to compare");
    return;
  }
  SplitMix64 rng(20261222);
  int projected = 0, clipped = 0;
  for (const Viewport vp : {Viewport{0, 0, 1920, 1080}, Viewport{0, 0, 257, 191}, Viewport{0, 0, 1, 1}}) {
    const ClipPlanes planes = ClipPlanes::forViewport(vp.width, vp.height);
    for (int group = 0; group < 20000; ++group) {
      VertexLanes<5> in;
      for (int l = 0; l < 8; ++l) {
        const float w = wOf(rng);
        const bool inside = rng.next() % 2; // half well inside: projected, as most vertices are
        in.position[0][l] = inside ? static_cast<float>(rng.uniform(-1.0, 1.0)) * w : coordinate(rng, w, planes.guardX);
        in.position[1][l] = inside ? static_cast<float>(rng.uniform(-1.0, 1.0)) * w : coordinate(rng, w, planes.guardY);
        in.position[2][l] = inside ? static_cast<float>(rng.uniform(-1.0, 1.0)) * w : coordinate(rng, w, 1.0F);
        in.position[3][l] = inside ? std::abs(w) + 0.5F : w;
        for (auto& v : in.varying) v[l] = static_cast<float>(rng.uniform(-1.0, 1.0));
      }
      ClipVertex<5> v[8], v1[8];
      ProjectedVertex p[8], p1[8];
      std::uint32_t o[8], o1[8];
      const float sentinel = -12345.0F;
      for (ClipVertex<5>& x : v) x.varying.fill(sentinel);
      for (ClipVertex<5>& x : v1) x.varying.fill(sentinel);
      wide(in, planes, vp, v, p, o);
      for (int l = 0; l < 8; ++l) {
        VertexLanes<5, 1> lane;
        for (int k = 0; k < 4; ++k) lane.position[k][0] = in.position[k][l];
        for (int k = 0; k < 5; ++k) lane.varying[k][0] = in.varying[k][l];
        one(lane, planes, vp, &v1[l], &p1[l], &o1[l]);
      }
      for (int l = 0; l < 8; ++l) {
        const glm::vec4 c(in.position[0][l], in.position[1][l], in.position[2][l], in.position[3][l]);
        float varyings[5];
        for (int k = 0; k < 5; ++k) varyings[k] = in.varying[k][l];
        INFO("viewport " << vp.width << "x" << vp.height << ", position " << c.x << " " << c.y << " " << c.z << " "
                         << c.w);
        {
          INFO("width 8");
          requireExpected(c, varyings, planes, vp, o[l], p[l], v[l], sentinel);
        }
        INFO("width 1");
        requireExpected(c, varyings, planes, vp, o1[l], p1[l], v1[l], sentinel);
        (o[l] ? clipped : projected) += 1;
      }
    }
  }
  // Both kinds were met, in numbers.
  CHECK(projected > 100000);
  CHECK(clipped > 100000);
}
#endif
