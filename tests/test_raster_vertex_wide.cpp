// The vertex stage's fixed-function part eight vertices at a time (vertex_wide.hpp) against the
// one-at-a-time ClipPlanes::outcode (clip.hpp) and project (setup.hpp), compiled here for AVX2 as
// the CPU backend's second build is (isa.hpp): for clip-space positions of every kind (inside the
// view volume, on and across each clip plane, behind the eye, w at and below kMinW, out to and
// past the guard band, huge, NaN and infinite), the same outcode bits, the same projected bits
// (everywhere, not only where the outcode is 0), and the vertices stored with their first K
// varyings, the rest left as they were. (A projection with a NaN is compared by its snapped
// integers only where the outcode is not 0: setup never reads it.)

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
#include "nprt/raster/vertex_wide.hpp"
namespace {
// The eight-at-a-time functions and the one-at-a-time ones, all compiled for AVX2 here (the CPU
// backend's AVX2 build runs both: the latter for a draw's last vertices).
void wide(const nprt::raster::VertexLanes<5>& in, const nprt::raster::ClipPlanes& planes,
          const nprt::raster::Viewport& vp, nprt::raster::ClipVertex<5>* v, nprt::raster::ProjectedVertex* p,
          std::uint32_t* o) {
  nprt::raster::detail::storeVertices8<3>(in, planes, vp, v, p, o);
}
std::uint32_t outcodeOne(const nprt::raster::ClipPlanes& planes, const glm::vec4& c) { return planes.outcode(c); }
nprt::raster::ProjectedVertex projectOne(const glm::vec4& c, const nprt::raster::Viewport& vp) {
  return nprt::raster::project(c, vp);
}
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
} // namespace

TEST_CASE("Vertex stage eight at a time: the outcodes, projections and vertices of one at a time", "[raster][simd]") {
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
    WARN("no AVX2 and FMA here: the wide vertex stage does not run on this CPU, nothing to compare");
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
      ClipVertex<5> v[8];
      ProjectedVertex p[8];
      std::uint32_t o[8];
      const float sentinel = -12345.0F;
      for (ClipVertex<5>& x : v) x.varying.fill(sentinel);
      wide(in, planes, vp, v, p, o);
      for (int l = 0; l < 8; ++l) {
        const glm::vec4 c(in.position[0][l], in.position[1][l], in.position[2][l], in.position[3][l]);
        INFO("viewport " << vp.width << "x" << vp.height << ", position " << c.x << " " << c.y << " " << c.z << " "
                         << c.w);
        REQUIRE(o[l] == outcodeOne(planes, c));
        const ProjectedVertex q = projectOne(c, vp);
        // Float bits wherever no NaN is made (which NaN an operation returns of two depends on
        // the operands' order, the compiler's choice for a commutative one), and where setup
        // reads them (outcode 0) always.
        if (o[l] == 0 || !(std::isnan(q.w.x) || std::isnan(q.w.y) || std::isnan(q.w.z) || std::isnan(q.w.invW)))
          REQUIRE(sameBits(&p[l].w, &q.w, sizeof q.w));
        REQUIRE(p[l].X == q.X);
        REQUIRE(p[l].Y == q.Y);
        REQUIRE(sameBits(&v[l].position, &c, sizeof c));
        for (int k = 0; k < 3; ++k) REQUIRE(sameBits(&v[l].varying[k], &in.varying[k][l], sizeof(float)));
        for (int k = 3; k < 5; ++k) REQUIRE(v[l].varying[k] == sentinel);
        (o[l] ? clipped : projected) += 1;
      }
    }
  }
  // Both kinds were met, in numbers.
  CHECK(projected > 100000);
  CHECK(clipped > 100000);
}
#endif
