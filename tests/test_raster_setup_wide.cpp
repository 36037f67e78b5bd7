// Triangle setup four at a time (setup_wide.hpp) against the one-at-a-time setupTriangleCoverage
// (setup.hpp), compiled here for AVX2 as the CPU backend's second build is (isa.hpp): for random
// triangles of every kind (pixel-sized with vertices on pixel centres, so edges pass through
// them; thin; large out to the guard band; degenerate), under every cull mode and polygon offset,
// the same triangles are accepted and every field of their records has the same bits (without the
// interpolation's fields, for a shader that reads no varyings, every other field).

#include "nprt/core/random.hpp"
#include "nprt/raster/state.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define NPRT_BUILD_AVX2 1
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#include "nprt/raster/setup_wide.hpp"
namespace {
// The two setups, compiled for AVX2 (a baseline function cannot inline them).
unsigned setupWide(const nprt::raster::ProjectedVertex* const (&v)[4][3], int count, const nprt::raster::Viewport& vp,
                   const nprt::raster::DrawState& state, bool d32f, const std::uint32_t (&ids)[4],
                   nprt::raster::SetupTriangle<1>* out) {
  return nprt::raster::setupTrianglesCoverage4(v, count, vp, state, d32f, ids, out);
}
unsigned setupWideDepthOnly(const nprt::raster::ProjectedVertex* const (&v)[4][3], int count,
                            const nprt::raster::Viewport& vp, const nprt::raster::DrawState& state, bool d32f,
                            const std::uint32_t (&ids)[4], nprt::raster::SetupTriangle<1>* out) {
  return nprt::raster::setupTrianglesCoverage4<false>(v, count, vp, state, d32f, ids, out);
}
bool setupOne(const nprt::raster::ProjectedVertex (&v)[3], const nprt::raster::Viewport& vp,
              const nprt::raster::DrawState& state, bool d32f, std::uint32_t id, nprt::raster::SetupTriangle<1>& out) {
  return nprt::raster::setupTriangleCoverage(v[0], v[1], v[2], vp, state, d32f, id, out);
}
} // namespace
#pragma GCC pop_options
#define NPRT_TEST_WIDE_SETUP 1
#endif

#if defined(NPRT_TEST_WIDE_SETUP)
using namespace nprt;
using namespace nprt::raster;

namespace {

// Everything setup writes of a triangle's record, field by field (bits, not values: -0 and NaN
// would count).
template <class T> bool sameBits(const T& a, const T& b) { return std::memcmp(&a, &b, sizeof a) == 0; }
std::string differences(const SetupTriangle<1>& a, const SetupTriangle<1>& b, bool barycentric = true) {
  std::string d;
  auto check = [&](bool same, const char* name) {
    if (!same) d += std::string(" ") + name;
  };
  for (int e = 0; e < 3; ++e) check(sameBits(a.edge[e], b.edge[e]), "edge");
  check(a.minX == b.minX && a.minY == b.minY && a.maxX == b.maxX && a.maxY == b.maxY, "bounds");
  check(sameBits(a.z0, b.z0) && sameBits(a.dzdx, b.dzdx) && sameBits(a.dzdy, b.dzdy), "depth");
  check(sameBits(a.x0, b.x0) && sameBits(a.y0, b.y0), "x0y0");
  check(a.primitiveId == b.primitiveId, "primitiveId");
  check(a.frontFacing == b.frontFacing, "frontFacing");
  check(a.line == b.line, "line");
  check(a.small == b.small, "small");
  check(sameBits(a.lineEdge, b.lineEdge), "lineEdge");
  if (!barycentric) return d; // not made for a shader that reads no varyings
  check(sameBits(a.b1x, b.b1x) && sameBits(a.b1y, b.b1y) && sameBits(a.b2x, b.b2x) && sameBits(a.b2y, b.b2y),
        "barycentric");
  for (int k = 0; k < 3; ++k) check(sameBits(a.invW[k], b.invW[k]), "invW");
  return d;
}

ProjectedVertex vertexAt(float x, float y, float z, float invW) {
  return {{x, y, z, invW}, static_cast<std::int32_t>(snap(x)), static_cast<std::int32_t>(snap(y))};
}

// A random triangle of kind `kind` in a w x h viewport.
void randomTriangle(SplitMix64& rng, int kind, int w, int h, ProjectedVertex (&v)[3]) {
  const double cx = rng.uniform(-20, w + 20), cy = rng.uniform(-20, h + 20);
  for (int k = 0; k < 3; ++k) {
    double x = 0, y = 0;
    switch (kind) {
    case 0: // within a pixel or two, vertices on pixel centres or on 1/256 steps around them
      x = std::floor(cx) + 0.5 + std::round(rng.uniform(-2, 2)) + (rng.uniform() < 0.5 ? 0 : rng.uniform(-1, 1));
      y = std::floor(cy) + 0.5 + std::round(rng.uniform(-2, 2)) + (rng.uniform() < 0.5 ? 0 : rng.uniform(-1, 1));
      break;
    case 1: // a few pixels
      x = cx + rng.uniform(-4, 4), y = cy + rng.uniform(-4, 4);
      break;
    case 2: // thin: long in one direction, a fraction of a pixel across
      x = cx + (k == 1 ? rng.uniform(-80, 80) : rng.uniform(-0.3, 0.3)), y = cy + rng.uniform(-0.3, 0.3);
      break;
    case 3: // large, out to the guard band (setup.hpp's budget: |x|, |y| < 2^14)
      x = rng.uniform(-12000, 12000), y = rng.uniform(-12000, 12000);
      break;
    default: // degenerate: a repeated vertex or three on a line
      x = k == 2 ? cx + 3 : cx + k * 1.5, y = k == 2 ? cy + 3 : cy + k * 1.5;
    }
    v[k] = vertexAt(static_cast<float>(x), static_cast<float>(y), static_cast<float>(rng.uniform()),
                    static_cast<float>(rng.uniform(0.1, 4)));
  }
  if (kind == 4 && rng.uniform() < 0.5) v[1] = v[0];
}

} // namespace

TEST_CASE("Wide setup: four triangles at a time accept the same triangles as setupTriangleCoverage, with "
          "records the same to the bit, for every kind of triangle, cull mode and polygon offset") {
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
    WARN("no AVX2 and FMA here: the wide setup does not run on this CPU, nothing to compare");
    return;
  }
  const int w = 300, h = 200;
  const Viewport vp{0, 0, w, h};
  SplitMix64 rng{20261221};
  std::size_t accepted = 0, rejected = 0, tinyAccepted = 0, tinyRejected = 0;
  for (const CullMode cull : {CullMode::None, CullMode::Back, CullMode::Front})
    for (int offset = 0; offset < 3; ++offset) {
      DrawState state;
      state.cull = cull;
      if (offset > 0) state.offsetFactor = 3.0F, state.offsetUnits = 1.0F;
      const bool d32f = offset == 2;
      for (int group = 0; group < 4000; ++group) {
        ProjectedVertex tri[4][3];
        const ProjectedVertex* v[4][3];
        std::uint32_t ids[4];
        const int count = 1 + group % 4;
        for (int l = 0; l < 4; ++l) {
          randomTriangle(rng, static_cast<int>(rng.next() % 5), w, h, tri[l]);
          for (int k = 0; k < 3; ++k) v[l][k] = &tri[l][k];
          ids[l] = static_cast<std::uint32_t>(4 * group + l);
        }
        SetupTriangle<1> wide[4], depthOnly[4];
        const unsigned mask = setupWide(v, count, vp, state, d32f, ids, wide);
        REQUIRE(setupWideDepthOnly(v, count, vp, state, d32f, ids, depthOnly) == mask);
        int written = 0;
        for (int l = 0; l < 4; ++l) {
          SetupTriangle<1> one;
          one.minX = 1, one.maxX = 0; // bounds left empty unless setup gets as far as making them
          const bool scalar = l < count && setupOne(tri[l], vp, state, d32f, ids[l], one);
          INFO("group " << group << " lane " << l << " of " << count);
          REQUIRE(((mask >> l) & 1u) == (scalar ? 1u : 0u));
          const bool tiny = one.minX <= one.maxX && one.minY <= one.maxY &&
                            (one.maxX - one.minX + 1) * (one.maxY - one.minY + 1) <= 4;
          if (l < count) (scalar ? accepted : rejected) += 1;
          if (l < count && tiny) (scalar ? tinyAccepted : tinyRejected) += 1;
          if (scalar) {
            REQUIRE(differences(depthOnly[written], one, false).empty());
            REQUIRE(differences(wide[written++], one).empty());
          }
        }
      }
    }
  // Every branch of setup was taken: both outcomes, and both for bounds of at most 4 pixels.
  CHECK(accepted > 1000);
  CHECK(rejected > 1000);
  CHECK(tinyAccepted > 100);
  CHECK(tinyRejected > 100);
}
#endif
