// Pass 2's interpolation eight lanes at once (visibility.hpp, interpolate8) against the lane-by-lane
// interpolateLane, both compiled here for AVX2 as the CPU backend's second build is (isa.hpp): for
// random triangles under perspective and random pixels in and around them, every built-in and
// every varying of every lane has the same bits. Varying counts 3, 6 and 12 take the masked loads
// of a partial vector, one whole vector and a vector and a part.

#include "nprt/core/random.hpp"
#include "nprt/raster/framebuffer.hpp"
#include "nprt/raster/state.hpp"

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include <catch2/catch.hpp>

#include <emmintrin.h>
#include <immintrin.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define NPRT_BUILD_AVX2 1
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#include "nprt/raster/visibility.hpp"
namespace {
using nprt::raster::FragmentLanes, nprt::raster::SetupTriangle, nprt::raster::VaryingPlanes;
// Both interpolations, compiled for AVX2 (a baseline function cannot inline them).
#define NPRT_BOTH(N)                                                                                                   \
  void wide(const SetupTriangle<N>* const(&t)[8], const VaryingPlanes<N>* const(&v)[8], const int(&px)[8],             \
            const int(&py)[8], FragmentLanes<N, 8>& q) {                                                               \
    nprt::raster::detail::interpolate8<true>(t, v, px, py, q);                                                         \
  }                                                                                                                    \
  void lane(const SetupTriangle<N>& t, const VaryingPlanes<N>& v, int px, int py, FragmentLanes<N, 8>& q, int l) {     \
    nprt::raster::detail::interpolateLane<false, 0, true>(t, v, px, py, q, l);                                         \
  }                                                                                                                    \
  bool setUp(const nprt::raster::ClipVertex<N>(&v)[3], const nprt::raster::Viewport& vp, std::uint32_t id,             \
             SetupTriangle<N>& out, VaryingPlanes<N>& planes) {                                                        \
    return nprt::raster::setupTriangle(v[0], v[1], v[2], vp, nprt::raster::DrawState{}, false, id, out, planes);       \
  }
NPRT_BOTH(3)
NPRT_BOTH(6)
NPRT_BOTH(12)
#undef NPRT_BOTH
} // namespace
#pragma GCC pop_options
#define NPRT_TEST_WIDE_INTERPOLATION 1
#endif

#if defined(NPRT_TEST_WIDE_INTERPOLATION)
using namespace nprt;
using namespace nprt::raster;

namespace {

bool sameBits(const float* a, const float* b, std::size_t n) { return std::memcmp(a, b, n * sizeof(float)) == 0; }

template <int N> void compareInterpolations(std::uint64_t seed) {
  const Viewport vp{0, 0, 300, 200};
  SplitMix64 rng{seed};
  // Random triangles in clip space (w from 0.2 to 5: strong perspective), some a pixel or two
  // across, some large; varyings of mixed magnitudes.
  std::vector<SetupTriangle<N>> tris;
  std::vector<VaryingPlanes<N>> made; // setup's planes, beside the records as a chunk keeps them (draw.hpp)
  while (tris.size() < 400) {
    ClipVertex<N> v[3];
    const bool tiny = tris.size() % 2 == 0;
    const double cx = rng.uniform(-1, 1), cy = rng.uniform(-1, 1);
    for (ClipVertex<N>& c : v) {
      const double w = rng.uniform(0.2, 5), r = tiny ? 0.01 : 0.8;
      c.position = glm::vec4(static_cast<float>((cx + rng.uniform(-r, r)) * w),
                             static_cast<float>((cy + rng.uniform(-r, r)) * w), static_cast<float>(rng.uniform(-w, w)),
                             static_cast<float>(w));
      for (float& f : c.varying) f = static_cast<float>(rng.uniform(-1, 1) * std::pow(10.0, rng.uniform(-3, 3)));
    }
    SetupTriangle<N> s;
    VaryingPlanes<N> planes;
    if (setUp(v, vp, static_cast<std::uint32_t>(tris.size()), s, planes)) tris.push_back(s), made.push_back(planes);
  }
  // The planes also from an array of their own, as a deferred primitive's (the last one at the end
  // of the allocation: a masked load must not read past it).
  std::vector<VaryingPlanes<N>> planes(tris.size());
  for (std::size_t i = 0; i < tris.size(); ++i) planes[i] = made[i];
  for (int group = 0; group < 4000; ++group) {
    const SetupTriangle<N>* t[8];
    const VaryingPlanes<N>* p[8];
    int px[8], py[8];
    // Runs of lanes on one primitive, as a row of a tile gives them.
    std::size_t k = rng.next() % tris.size();
    for (int l = 0; l < 8; ++l) {
      if (rng.uniform() < 0.4) k = l == 0 && group % 3 == 0 ? tris.size() - 1 : rng.next() % tris.size();
      t[l] = &tris[k];
      p[l] = group % 2 ? &planes[k] : &made[k];
      px[l] = std::clamp(t[l]->minX + static_cast<int>(rng.next() % 5) - 1, 0, vp.width - 1);
      py[l] = std::clamp(t[l]->minY + static_cast<int>(rng.next() % 5) - 1, 0, vp.height - 1);
    }
    FragmentLanes<N, 8> a{}, b{};
    wide(t, p, px, py, a);
    for (int l = 0; l < 8; ++l) lane(*t[l], *p[l], px[l], py[l], b, l);
    INFO("group " << group);
    REQUIRE(sameBits(a.fragCoordX, b.fragCoordX, 8));
    REQUIRE(sameBits(a.fragCoordY, b.fragCoordY, 8));
    REQUIRE(sameBits(a.fragDepth, b.fragDepth, 8));
    REQUIRE(std::equal(a.primitiveId, a.primitiveId + 8, b.primitiveId));
    REQUIRE(std::equal(a.frontFacing, a.frontFacing + 8, b.frontFacing));
    for (int v = 0; v < N; ++v) {
      INFO("varying " << v);
      REQUIRE(sameBits(a.varying[v], b.varying[v], 8));
    }
  }
}

} // namespace

TEST_CASE("Wide interpolation: eight lanes at once, the same bits as lane by lane") {
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
    WARN("no AVX2 and FMA here: the wide interpolation does not run on this CPU, nothing to compare");
    return;
  }
  compareInterpolations<3>(3);
  compareInterpolations<6>(6);
  compareInterpolations<12>(12);
}
#endif
