// Interpolation and depth: perspective-correct varyings against the analytic value, depth linear
// in window space with D24 rounding, depth functions, polygon offset, determinism across threads.

#include "raster_support.hpp"

#include "nprt/core/parallel.hpp"

#include <catch2/catch.hpp>
#include <glm/geometric.hpp>

#include <cmath>

using namespace nprt;
using namespace nprt::test;

namespace {
// Perspective projection, column-major as GL: fovy 90 degrees, aspect w/h, near 0.5, far 20.
glm::dmat4 perspective(double aspect) {
  const double n = 0.5, f = 20;
  glm::dmat4 p(0.0);
  p[0][0] = 1.0 / aspect;
  p[1][1] = 1.0;
  p[2][2] = -(f + n) / (f - n);
  p[2][3] = -1.0;
  p[3][2] = -2.0 * f * n / (f - n);
  return p;
}
} // namespace

TEST_CASE("Perspective-correct varyings on a tilted quad match the analytic value", "[raster][interpolation]") {
  const int w = 96, h = 64;
  // A quad in eye space, strongly tilted in depth: corners with (u, v) texture coordinates.
  const glm::dvec3 e[4] = {{-2, -1.5, -1.2}, {2, -1.5, -6}, {2, 1.5, -6}, {-2, 1.5, -1.2}};
  const double uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const glm::dmat4 proj = perspective(double(w) / h);
  std::vector<glm::vec4> pos;
  std::vector<std::array<float, 2>> var;
  for (int i = 0; i < 4; ++i) {
    pos.emplace_back(proj * glm::dvec4(e[i], 1.0));
    var.push_back({static_cast<float>(uv[i][0]), static_cast<float>(uv[i][1])});
  }
  raster::Framebuffer fb(w, h);
  fb.clear({0, 0, 0, 0});
  struct Capture : ClipShader<2> {
    std::vector<glm::vec2>* out;
    std::uint8_t fragment(const raster::FragmentQuad<2>& q, glm::vec4 (&c)[4]) const {
      for (int l = 0; l < 4; ++l) {
        c[l] = glm::vec4(1);
        if (q.coverage & (1u << l))
          (*out)[static_cast<std::size_t>(q.fragCoordY[l]) * width + static_cast<std::size_t>(q.fragCoordX[l])] = {
              q.varying[0][l], q.varying[1][l]};
      }
      return 0xF;
    }
  };
  std::vector<glm::vec2> got(static_cast<std::size_t>(w) * h, glm::vec2(-1));
  Capture s;
  s.positions = &pos, s.varyings = &var, s.width = w, s.out = &got;
  raster::drawTriangles(fb, raster::DrawState{}, s, 4, std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3});

  // Analytic: the eye ray through each pixel centre meets the quad's plane; (u, v) from the
  // bilinear (here affine: the quad is a parallelogram) parametrisation.
  const glm::dvec3 o = e[0], du = e[1] - e[0], dv = e[3] - e[0], nrm = glm::cross(du, dv);
  double worst = 0;
  int n = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const glm::vec2 g = got[static_cast<std::size_t>(y) * w + x];
      if (g.x < 0) continue;
      const double ndcX = 2.0 * (x + 0.5) / w - 1, ndcY = 2.0 * (y + 0.5) / h - 1;
      const glm::dvec3 dir(ndcX * double(w) / h, ndcY, -1.0);
      const double t = glm::dot(o, nrm) / glm::dot(dir, nrm);
      const glm::dvec3 p = t * dir - o;
      const double u = glm::dot(p, du) / glm::dot(du, du), v = glm::dot(p, dv) / glm::dot(dv, dv);
      worst = std::max({worst, std::abs(u - g.x), std::abs(v - g.y)});
      ++n;
    }
  CHECK(n > w * h / 3);
  // float evaluation of planes at window coordinates ~100: a few ulps of 1 (2^-23 ~ 1.2e-7 each).
  CHECK(worst < 2e-5);
  // And affine interpolation would be far off: the same quad has u(centre of screen) != 0.5.
}

TEST_CASE("Depth: linear in window space, stored as round(z (2^24 - 1))", "[raster][depth]") {
  const int w = 16, h = 16;
  for (double z : {0.0, 0.25, 0.3, 0.5, 0.7071, 0.999999, 1.0}) {
    const std::vector<glm::vec4> pos{fromWindow(-1, -1, z, w, h), fromWindow(40, -1, z, w, h),
                                     fromWindow(-1, 40, z, w, h)};
    raster::Framebuffer fb(w, h);
    ClipShader<0> s{&pos};
    raster::DrawState st;
    st.depthFunc = raster::DepthFunc::Always;
    raster::drawTriangles(fb, st, s, 3, std::vector<std::uint32_t>{0, 1, 2});
    const float zw = static_cast<float>(2.0 * z - 1.0) * 0.5F + 0.5F; // what the viewport transform computes
    const auto expected = static_cast<std::uint32_t>(std::nearbyint(double(zw) * raster::kD24Max));
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) CHECK(fb.depthBits(x, y) == expected);
  }
  // A slanted plane: depth at each pixel centre within one D24 step of the exact linear value.
  const std::vector<glm::vec4> pos{fromWindow(0, 0, 0.1, w, h), fromWindow(16, 0, 0.9, w, h),
                                   fromWindow(0, 16, 0.5, w, h)};
  raster::Framebuffer fb(w, h);
  ClipShader<0> s{&pos};
  raster::drawTriangles(fb, raster::DrawState{}, s, 3, std::vector<std::uint32_t>{0, 1, 2});
  for (int y = 0; y < h; ++y)
    for (int x = 0; x + y < 15; ++x) {
      const double exact = 0.1 + 0.8 * (x + 0.5) / 16 + 0.4 * (y + 0.5) / 16;
      CHECK(std::abs(double(fb.depthBits(x, y)) - exact * raster::kD24Max) <= 1.0);
    }
}

TEST_CASE("Depth functions: LESS keeps the first of equals, LEQUAL the last, ALWAYS the last", "[raster][depth]") {
  const int w = 8, h = 8;
  // Two full-screen triangles pairs: A at depth 0.5 coloured red, B at depth 0.5 (equal) or 0.3.
  auto render = [&](raster::DepthFunc f, double zb) {
    std::vector<glm::vec4> pos;
    std::vector<std::array<float, 1>> var;
    for (double z : {0.5, zb}) {
      for (auto [x, y] : {std::pair{-1.0, -1.0}, {30.0, -1.0}, {-1.0, 30.0}}) pos.push_back(fromWindow(x, y, z, w, h));
    }
    for (float c : {0.2F, 0.2F, 0.2F, 0.8F, 0.8F, 0.8F}) var.push_back({c});
    raster::Framebuffer fb(w, h);
    ClipShader<1> s{&pos, &var};
    raster::DrawState st;
    st.depthFunc = f;
    raster::drawTriangles(fb, st, s, 6, std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5});
    return fb.colour(3, 3)[0];
  };
  const std::uint8_t first = 51, second = 204;
  CHECK(render(raster::DepthFunc::Less, 0.5) == first);
  CHECK(render(raster::DepthFunc::LEqual, 0.5) == second);
  CHECK(render(raster::DepthFunc::Less, 0.3) == second);
  CHECK(render(raster::DepthFunc::Less, 0.7) == first);
  CHECK(render(raster::DepthFunc::Always, 0.7) == second);
}

TEST_CASE("Polygon offset: units move depth by r = 1 / (2^24 - 1), factor by the slope", "[raster][depth]") {
  const int w = 16, h = 16;
  auto depthAt = [&](double z0, double z1, float factor, float units, int x, int y) {
    const std::vector<glm::vec4> pos{fromWindow(0, 0, z0, w, h), fromWindow(16, 0, z1, w, h),
                                     fromWindow(0, 16, z0, w, h)};
    raster::Framebuffer fb(w, h);
    ClipShader<0> s{&pos};
    raster::DrawState st;
    st.offsetFactor = factor;
    st.offsetUnits = units;
    raster::drawTriangles(fb, st, s, 3, std::vector<std::uint32_t>{0, 1, 2});
    return static_cast<long>(fb.depthBits(x, y));
  };
  // Flat at z = 0.25 (exact after the transform, 0.25 (2^24 - 1) = ...3.75, no tie): units add whole steps.
  CHECK(depthAt(0.25, 0.25, 0, 4, 2, 2) - depthAt(0.25, 0.25, 0, 0, 2, 2) == 4);
  CHECK(depthAt(0.25, 0.25, 0, -3, 2, 2) - depthAt(0.25, 0.25, 0, 0, 2, 2) == -3);
  // Slope dz/dx = 0.4 / 16 per pixel: factor 2 adds 0.05 (in D24 steps, within rounding).
  const double expected = 2 * 0.4 / 16 * raster::kD24Max;
  CHECK(std::abs(depthAt(0.3, 0.7, 2, 0, 3, 3) - depthAt(0.3, 0.7, 0, 0, 3, 3) - expected) <= 2.0);
}

namespace {
/// `count` triangles of radius up to `radius` pixels about random centres (some off screen), at
/// random depths, three random varyings a vertex, drawn in order (indices 0, 1, 2, ...).
struct Soup {
  std::vector<glm::vec4> pos;
  std::vector<std::array<float, 3>> var;
  std::vector<std::uint32_t> idx;
};
Soup randomSoup(std::uint64_t seed, int count, double radius, int w, int h) {
  Rng rng{seed};
  Soup s;
  for (int t = 0; t < count; ++t) {
    const double cx = rng.uniform(-20, w + 20), cy = rng.uniform(-20, h + 20), r = rng.uniform(0.3, radius);
    for (int k = 0; k < 3; ++k) {
      s.pos.push_back(fromWindow(cx + rng.uniform(-r, r), cy + rng.uniform(-r, r), rng.uniform(0, 1), w, h));
      s.var.push_back(
          {static_cast<float>(rng.uniform()), static_cast<float>(rng.uniform()), static_cast<float>(rng.uniform())});
      s.idx.push_back(static_cast<std::uint32_t>(s.idx.size()));
    }
  }
  return s;
}
} // namespace

TEST_CASE("Determinism: the same pixels for 1, 2, 7 and 64 threads and across runs", "[raster][threads]") {
  const int w = 300, h = 200;
  // A soup of 20,000 overlapping triangles at random depths, many crossing tile boundaries.
  const auto [pos, var, idx] = randomSoup(2024, 20000, 40, w, h);
  auto render = [&](int threads) {
    raster::Framebuffer fb(w, h, raster::DepthFormat::D24, true);
    ClipShader<3> s{&pos, &var};
    parallel::withThreads(threads, [&] {
      raster::drawTriangles(fb, raster::DrawState{}, s, static_cast<std::uint32_t>(pos.size()), idx);
    });
    return std::pair{fb.colours(), fb.primitiveIdStorage()};
  };
  const auto reference = render(1);
  for (int threads : {1, 2, 7, 64}) {
    INFO(threads << " threads");
    const auto r = render(threads);
    CHECK(r.first == reference.first);
    CHECK(r.second == reference.second);
  }
}

TEST_CASE("Batches: a draw split into batches of chunks gives the pixels of one whole draw", "[raster][threads]") {
  // 20,000 overlapping triangles at random depths = 5 chunks of 4096: batches of 1, 2 and 3 chunks
  // (setups and bins of one batch rasterized before the next) against the whole draw at once,
  // with the clear done by the tiles (first batch only) and by the framebuffer before the draw.
  const int w = 256, h = 160;
  const auto [pos, var, idx] = randomSoup(77, 20000, 30, w, h);
  const raster::Rgba8 grey{90, 90, 90, 255};
  const raster::ClearValues clearValues{grey, 1.0F};
  auto render = [&](std::size_t batchChunks, bool tileClear) {
    raster::Framebuffer fb(w, h, raster::DepthFormat::D24, true);
    raster::DrawState state;
    state.batchChunks = batchChunks;
    if (tileClear)
      state.clear = &clearValues;
    else
      fb.clear(grey, 1.0F);
    ClipShader<3> s{&pos, &var};
    raster::drawTriangles(fb, state, s, static_cast<std::uint32_t>(pos.size()), idx);
    return std::tuple{fb.colours(), fb.depthStorage(), fb.primitiveIdStorage()};
  };
  const auto whole = render(64, false);
  std::size_t drawn = 0;
  for (auto id : std::get<2>(whole)) drawn += id != raster::kNoPrimitive;
  REQUIRE(drawn > static_cast<std::size_t>(w * h) / 2); // most pixels covered
  for (std::size_t batch : {1, 2, 3, 64})
    for (bool tileClear : {false, true}) {
      INFO(batch << " chunks a batch, clear by the " << (tileClear ? "tiles" : "framebuffer"));
      CHECK(render(batch, tileClear) == whole);
    }
}

namespace {
struct Discarding : ClipShader<0> {
  static constexpr bool kMayDiscard = true;
  std::uint8_t fragment(const raster::FragmentQuad<0>& q, glm::vec4 (&c)[4]) const {
    std::uint8_t keep = 0;
    for (int l = 0; l < 4; ++l) {
      c[l] = glm::vec4(1.0F, 0.5F, 0.25F, 0.25F);
      if ((static_cast<int>(q.fragCoordX[l]) + static_cast<int>(q.fragCoordY[l])) % 2 == 0) keep |= 1u << l;
    }
    return keep; // a checkerboard of discards
  }
};
} // namespace

TEST_CASE("Discard keeps the pixel as it was, blending is src a + dst (1 - a)", "[raster][fragment]") {
  const int w = 8, h = 8;
  const std::vector<glm::vec4> pos{fromWindow(-1, -1, 0.5, w, h), fromWindow(30, -1, 0.5, w, h),
                                   fromWindow(-1, 30, 0.5, w, h)};
  raster::Framebuffer fb(w, h);
  fb.clear({0, 0, 255, 255});
  Discarding s;
  s.positions = &pos;
  raster::DrawState st;
  raster::drawTriangles(fb, st, s, 3, std::vector<std::uint32_t>{0, 1, 2});
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool kept = (x + y) % 2 == 0;
      CHECK(fb.colour(x, y) == (kept ? raster::Rgba8{255, 128, 64, 64} : raster::Rgba8{0, 0, 255, 255}));
      CHECK(fb.depthBits(x, y) == (kept ? raster::depthToD24(0.5F) : raster::depthToD24(1.0F)));
    }
  // Blending onto the same target: 0.25 src + 0.75 dst, per channel, then round to nearest.
  st.blend = true;
  st.depthFunc = raster::DepthFunc::Always;
  raster::drawTriangles(fb, st, s, 3, std::vector<std::uint32_t>{0, 1, 2});
  const auto blend = [](float src, std::uint8_t dst) { return raster::toUnorm8(src * 0.25F + dst / 255.0F * 0.75F); };
  CHECK(fb.colour(0, 0) == raster::Rgba8{blend(1, 255), blend(0.5F, 128), blend(0.25F, 64), blend(0.25F, 64)});
  CHECK(fb.colour(1, 0) == raster::Rgba8{0, 0, 255, 255}); // still discarded
}

TEST_CASE("Pixel trace: every primitive over the pixel is listed, a depth-failed one too", "[raster][trace]") {
  // Two full-viewport triangles, the near one first: the far one fails the depth test in every
  // lane of the quad, and the trace (--debug-pixel) must still show it, with its depth and "fails".
  const int w = 16, h = 16;
  std::vector<glm::vec4> pos;
  for (double z : {0.25, 0.75})
    for (auto [x, y] : {std::pair{-1.0, -1.0}, {3.0 * w, -1.0}, {-1.0, 3.0 * h}})
      pos.push_back(test::fromWindow(x, y, z, w, h));
  const std::vector<std::uint32_t> idx{0, 1, 2, 3, 4, 5};
  raster::Framebuffer fb(w, h);
  test::ClipShader<0> s{&pos};
  raster::PixelTrace trace;
  trace.x = 5, trace.y = 9;
  raster::DrawState st;
  st.trace = &trace;
  raster::drawTriangles(fb, st, s, static_cast<std::uint32_t>(pos.size()), idx);
  REQUIRE(trace.fragments.size() == 2);
  CHECK(trace.fragments[0].primitiveId == 0);
  CHECK(trace.fragments[0].covered);
  CHECK(trace.fragments[0].depthPass);
  CHECK(trace.fragments[0].kept);
  CHECK(trace.fragments[1].primitiveId == 1);
  CHECK(trace.fragments[1].covered);
  CHECK_FALSE(trace.fragments[1].depthPass);
  CHECK_FALSE(trace.fragments[1].kept);
  CHECK(trace.fragments[1].depth == raster::depthToD24(0.75F));
  CHECK(trace.fragments[1].stored == raster::depthToD24(0.25F));
}

namespace {
/// ClipShader<3> whose fragment stage declares that it reads none of its varyings (shader.hpp).
struct NoVaryingsShader : test::ClipShader<3> {
  static constexpr bool kReadsVaryings = false;
};
} // namespace

TEST_CASE("Pixel trace: the varyings at the pixel, none for a shader that reads none", "[raster][trace]") {
  // One triangle over the viewport whose vertices carry the same varyings: at every pixel
  // v0 + w1 (v1 - v0) + w2 (v2 - v0) is v0 exactly. A shader that reads none may leave them unmade
  // (the styles' vertex stage does), and the trace then shows none rather than made-up values.
  const int w = 16, h = 16;
  std::vector<glm::vec4> pos;
  for (auto [x, y] : {std::pair{-1.0, -1.0}, {3.0 * w, -1.0}, {-1.0, 3.0 * h}})
    pos.push_back(test::fromWindow(x, y, 0.5, w, h));
  const std::vector<std::array<float, 3>> var(3, {0.25F, 0.5F, 0.75F});
  auto traced = [&](const auto& shader) {
    raster::Framebuffer fb(w, h);
    raster::PixelTrace trace;
    trace.x = 5, trace.y = 9;
    raster::DrawState st;
    st.trace = &trace;
    raster::drawTriangles(fb, st, shader, 3, std::vector<std::uint32_t>{0, 1, 2});
    REQUIRE(trace.fragments.size() == 1);
    CHECK(trace.fragments[0].covered);
    return trace.fragments[0].varyings;
  };
  const test::ClipShader<3> reads{&pos, &var};
  CHECK(traced(reads) == std::vector<float>{0.25F, 0.5F, 0.75F});
  CHECK(traced(NoVaryingsShader{reads}).empty());
}

namespace {
/// A mesh split per face corner, as the hatching styles draw it: vertex i is corner i, its position
/// that of mesh vertex cornerOf[i], its first varying that vertex's (shared), the others its own.
/// A visibility-buffer shader (its planes deferred), with the vertex stage split for shared
/// positions (raster/shader.hpp).
struct CornerShader {
  static constexpr int kVaryings = 3;
  static constexpr int kSharedVaryings = 1;
  static constexpr bool kMayDiscard = false;
  static constexpr bool kNoSideEffects = true;
  const std::vector<glm::vec4>* positions;   ///< the mesh's, in clip space
  const std::vector<float>* positionVarying; ///< the mesh's
  const std::vector<std::uint32_t>* cornerOf;
  const std::vector<std::array<float, 3>>* cornerVaryings; ///< [1], [2]: the corner's own
  void vertex(std::uint32_t i, glm::vec4& pos, float* out) const {
    position((*cornerOf)[i], pos, out);
    varyings(i, out);
  }
  void position(std::uint32_t p, glm::vec4& pos, float* out) const {
    pos = (*positions)[p];
    out[0] = (*positionVarying)[p];
  }
  void varyings(std::uint32_t i, float* out) const {
    for (int k = 1; k < 3; ++k) out[k] = (*cornerVaryings)[i][k];
  }
  std::uint8_t fragment(const raster::FragmentQuad<3>& q, glm::vec4 (&c)[4]) const {
    for (int l = 0; l < 4; ++l) c[l] = glm::vec4(q.varying[0][l], q.varying[1][l], q.varying[2][l], 1.0F);
    return 0xF;
  }
};
/// The same shader without the split: every corner through the vertex stage, planes made at setup.
struct CornerShaderWhole : CornerShader {
  static constexpr bool kNoSideEffects = false;
};
} // namespace

TEST_CASE("Deferred planes: shared positions and indexed draws give the image of plain arrays, clipped triangles too",
          "[raster][interpolation]") {
  // A mesh of 1,500 positions in clip space, some behind the eye (w < 0), some before the near plane
  // or outside the guard band, and 6,000 random triangles over them: many are clipped, whose planes
  // are made at setup, the others' only where they own a pixel.
  const int w = 160, h = 120;
  Rng rng{99};
  std::vector<glm::vec4> positions;
  std::vector<float> positionVarying;
  for (int i = 0; i < 1500; ++i) {
    positionVarying.push_back(static_cast<float>(rng.uniform()));
    const double cw = rng.uniform() < 0.1 ? rng.uniform(-0.5, 0.05) : rng.uniform(0.2, 2.0);
    const double spread = rng.uniform() < 0.05 ? 20000.0 : 1.3;
    positions.emplace_back(static_cast<float>(rng.uniform(-spread, spread) * cw),
                           static_cast<float>(rng.uniform(-spread, spread) * cw),
                           static_cast<float>(rng.uniform(-1.2, 1.0) * cw), static_cast<float>(cw));
  }
  std::vector<std::uint32_t> cornerOf, sequential;
  std::vector<std::array<float, 3>> varyings;
  std::size_t crossing = 0; // triangles with vertices on both sides of the near plane
  for (int t = 0; t < 6000; ++t) {
    int behind = 0;
    for (int k = 0; k < 3; ++k) {
      const auto p = static_cast<std::uint32_t>(rng.uniform(0, 1499.999));
      cornerOf.push_back(p);
      behind += positions[p].z < -positions[p].w;
      varyings.push_back(
          {static_cast<float>(rng.uniform()), static_cast<float>(rng.uniform()), static_cast<float>(rng.uniform())});
      sequential.push_back(static_cast<std::uint32_t>(sequential.size()));
    }
    crossing += behind == 1 || behind == 2;
  }
  REQUIRE(crossing > 500);

  const CornerShader split{&positions, &positionVarying, &cornerOf, &varyings};
  const CornerShaderWhole whole{split};
  const auto corners = static_cast<std::uint32_t>(cornerOf.size());
  auto render = [&](auto&& draw) {
    raster::Framebuffer fb(w, h, raster::DepthFormat::D24, true);
    draw(fb);
    return std::tuple{fb.colours(), fb.depthStorage(), fb.primitiveIdStorage()};
  };
  const raster::DrawState state;
  // The reference: fragment by fragment (no visibility buffer), planes made at setup.
  const auto reference =
      render([&](raster::Framebuffer& fb) { raster::drawTriangleArrays(fb, state, whole, corners); });
  std::size_t drawn = 0;
  for (auto id : std::get<2>(reference)) drawn += id != raster::kNoPrimitive;
  REQUIRE(drawn > static_cast<std::size_t>(w * h) / 2);
  CHECK(render([&](raster::Framebuffer& fb) { raster::drawTriangleArrays(fb, state, split, corners); }) == reference);
  CHECK(render([&](raster::Framebuffer& fb) {
          raster::drawTriangleArraysSharedPositions(fb, state, split, cornerOf,
                                                    static_cast<std::uint32_t>(positions.size()));
        }) == reference);
  CHECK(render([&](raster::Framebuffer& fb) { raster::drawTriangles(fb, state, split, corners, sequential); }) ==
        reference);
  // Culling and two threads against one change nothing either.
  for (const raster::CullMode cull : {raster::CullMode::Back, raster::CullMode::Front}) {
    raster::DrawState culled;
    culled.cull = cull;
    const auto ref = render([&](raster::Framebuffer& fb) { raster::drawTriangleArrays(fb, culled, whole, corners); });
    for (int threads : {1, 2})
      parallel::withThreads(threads, [&] {
        CHECK(render([&](raster::Framebuffer& fb) {
                raster::drawTriangleArraysSharedPositions(fb, culled, split, cornerOf,
                                                          static_cast<std::uint32_t>(positions.size()));
              }) == ref);
      });
  }
}
