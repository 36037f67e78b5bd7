// Pass 1 of the visibility buffer for small triangles (visibility.hpp, resolveSmallD24: one
// template over the lane type) at both widths, 8 (a row of eight lanes, or two rows of four for
// bounds at most 4 pixels wide) and 1, compiled here for AVX2 as the CPU backend's second build is
// (isa.hpp), against the exact 64-bit path pixel by pixel (resolveByPixel: the record with `small`
// cleared): random small triangles, three at a time into a random tile that clips them, over
// random stored depths, under every depth function and with depth writes on and off; the depth
// buffer, the owners, the counts and the written bounds are the same.

#include "nprt/core/random.hpp"
#include "nprt/raster/framebuffer.hpp"
#include "nprt/raster/state.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define NPRT_BUILD_AVX2 1
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#include "nprt/raster/visibility.hpp"
namespace {
using nprt::raster::SetupTriangle, nprt::raster::Tile, nprt::raster::TileVisibility, nprt::raster::TileCounts;
// Pass 1 of one primitive and setup, compiled for AVX2 (a baseline function cannot inline them).
// The AVX2 build's choice (eight lanes for a small primitive, 64 bits pixel by pixel otherwise).
void resolve(const SetupTriangle<1>& t, std::uint32_t index, const Tile& tile, const nprt::raster::DrawState& state,
             nprt::raster::Framebuffer& fb, TileVisibility& vis, TileCounts& counts) {
  nprt::raster::detail::resolveVisibility(t, index, tile, state, fb, vis, counts);
}
// One lane, as the baseline build runs a small primitive.
void resolveOne(const SetupTriangle<1>& t, std::uint32_t index, const Tile& tile, const nprt::raster::DrawState& state,
                nprt::raster::Framebuffer& fb, TileVisibility& vis, TileCounts& counts) {
  const int x0 = std::max(t.minX, tile.x0), x1 = std::min(t.maxX + 1, tile.x1);
  const int y0 = std::max(t.minY, tile.y0), y1 = std::min(t.maxY + 1, tile.y1);
  if (x0 < x1 && y0 < y1)
    nprt::raster::detail::resolveSmallD24<nprt::raster::Lanes<1>, 3, 1>(t, index, tile, state, fb, vis, counts, x0, x1,
                                                                        y0, y1);
}
bool setup(const nprt::raster::ProjectedVertex (&v)[3], const nprt::raster::Viewport& vp,
           const nprt::raster::DrawState& state, std::uint32_t id, SetupTriangle<1>& out) {
  return nprt::raster::setupTriangleCoverage(v[0], v[1], v[2], vp, state, false, id, out);
}
} // namespace
#pragma GCC pop_options
#define NPRT_TEST_PASS1 1
#endif

#if defined(NPRT_TEST_PASS1)
using namespace nprt;
using namespace nprt::raster;

namespace {

ProjectedVertex vertexAt(float x, float y, float z) {
  return {{x, y, z, 1.0F}, static_cast<std::int32_t>(snap(x)), static_cast<std::int32_t>(snap(y))};
}

// A random triangle a few pixels across (up to `size`) around (cx, cy); with `onCentres`, its
// vertices on pixel centres so that edges pass through them (the ownership rules decide).
void randomTriangle(SplitMix64& rng, double cx, double cy, double size, bool onCentres, ProjectedVertex (&v)[3]) {
  for (int k = 0; k < 3; ++k) {
    double x = cx + rng.uniform(-size, size), y = cy + rng.uniform(-size, size);
    if (onCentres) x = std::floor(x) + 0.5, y = std::floor(y) + 0.5;
    v[k] = vertexAt(static_cast<float>(x), static_cast<float>(y), static_cast<float>(rng.uniform()));
  }
}

} // namespace

TEST_CASE("Pass 1 at widths 8 and 1: small triangles give the exact path's depths, owners and counts") {
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
    WARN("no AVX2 and FMA here: pass 1's AVX2 build does not run on this CPU, nothing to compare");
    return;
  }
  const int w = 200, h = 150;
  const Viewport vp{0, 0, w, h};
  SplitMix64 rng{20261222};
  Framebuffer wide(w, h), one(w, h), exact(w, h);
  auto visWide = std::make_unique<TileVisibility>(), visOne = std::make_unique<TileVisibility>(),
       visExact = std::make_unique<TileVisibility>();
  std::size_t narrow = 0, broad = 0, fragments = 0, passed = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    DrawState state;
    state.depthFunc = static_cast<DepthFunc>(trial % 3);
    state.depthWrite = (trial / 3) % 4 != 0;
    state.depthTest = (trial / 12) % 8 != 0;
    // A tile of the 64-pixel grid (the last ones cut by the viewport), its stored depths random.
    const int tx = static_cast<int>(rng.next() % 4), ty = static_cast<int>(rng.next() % 3);
    const Tile tile{64 * tx, 64 * ty, std::min(64 * tx + 64, w), std::min(64 * ty + 64, h)};
    for (std::uint32_t& d : wide.depthStorage()) d = static_cast<std::uint32_t>(rng.next() % 16777216u);
    exact.depthStorage() = one.depthStorage() = wide.depthStorage();
    TileCounts countsWide, countsOne, countsExact;
    visWide->reset(), visOne->reset(), visExact->reset();
    // Three triangles near the tile's edges or inside it, a few pixels to 20 across.
    for (std::uint32_t i = 0; i < 3; ++i) {
      ProjectedVertex v[3];
      const double size = rng.uniform() < 0.7 ? rng.uniform(0.5, 3) : rng.uniform(3, 20);
      randomTriangle(rng, tile.x0 + rng.uniform(-4, 68), tile.y0 + rng.uniform(-4, 68), size, rng.uniform() < 0.3, v);
      SetupTriangle<1> t;
      if (!setup(v, vp, state, i, t) || !t.small) continue;
      const int cols = std::min(t.maxX + 1, tile.x1) - std::max(t.minX, tile.x0);
      (cols <= 4 ? narrow : broad) += cols > 0 ? 1 : 0;
      resolve(t, i, tile, state, wide, *visWide, countsWide);
      resolveOne(t, i, tile, state, one, *visOne, countsOne);
      t.small = false; // the 64-bit path, pixel by pixel
      resolve(t, i, tile, state, exact, *visExact, countsExact);
    }
    INFO("trial " << trial);
    for (const auto* c : {&wide, &one}) REQUIRE(c->depthStorage() == exact.depthStorage());
    for (const TileVisibility* v : {visWide.get(), visOne.get()}) {
      REQUIRE(std::memcmp(v->owner, visExact->owner, sizeof v->owner) == 0);
      REQUIRE(v->minX == visExact->minX);
      REQUIRE(v->minY == visExact->minY);
      REQUIRE(v->maxX == visExact->maxX);
      REQUIRE(v->maxY == visExact->maxY);
    }
    for (const TileCounts* c : {&countsWide, &countsOne}) {
      REQUIRE(c->fragments == countsExact.fragments);
      REQUIRE(c->depthPassed == countsExact.depthPassed);
    }
    fragments += countsExact.fragments, passed += countsExact.depthPassed;
    std::fill(std::begin(visWide->owner), std::end(visWide->owner), TileVisibility::kNone);
    std::fill(std::begin(visOne->owner), std::end(visOne->owner), TileVisibility::kNone);
    std::fill(std::begin(visExact->owner), std::end(visExact->owner), TileVisibility::kNone);
  }
  // Both layouts ran, on fragments that passed and failed the depth test.
  CHECK(narrow > 3000);
  CHECK(broad > 1000);
  CHECK(passed > 10000);
  CHECK(fragments - passed > 10000);
}
#endif
