// Line rasterization: GL's diamond-exit rule (GL 4.6 §14.5.1) on known cases, one fragment per
// column for x-major lines, wide lines, and the depth test on lines.

#include "raster_support.hpp"

#include <catch2/catch.hpp>

#include <map>
#include <set>

using namespace nprt;
using namespace nprt::test;

namespace {
std::set<std::pair<int, int>> linePixels(int w, int h, std::vector<glm::dvec2> ends, float width = 1.0F) {
  std::vector<glm::vec4> pos;
  for (auto e : ends) pos.push_back(fromWindow(e.x, e.y, 0.5, w, h));
  raster::Framebuffer fb(w, h);
  std::vector<int> counts(static_cast<std::size_t>(w) * h, 0);
  ClipShader<0> s{&pos, nullptr, &counts, w};
  raster::DrawState st;
  st.depthTest = false;
  st.lineWidth = width;
  std::vector<std::uint32_t> idx;
  for (std::uint32_t i = 0; i < pos.size(); ++i) idx.push_back(i);
  raster::drawLines(fb, st, s, static_cast<std::uint32_t>(pos.size()), idx);
  std::set<std::pair<int, int>> lit;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      REQUIRE(counts[y * w + x] <= 1);
      if (counts[y * w + x]) lit.insert({x, y});
    }
  return lit;
}
using Pixels = std::set<std::pair<int, int>>;
} // namespace

TEST_CASE("Lines: diamond exit between pixel centres (the end pixel is not drawn)", "[raster][lines]") {
  CHECK(linePixels(10, 10, {{1.5, 2.5}, {6.5, 2.5}}) == Pixels{{1, 2}, {2, 2}, {3, 2}, {4, 2}, {5, 2}});
  CHECK(linePixels(10, 10, {{6.5, 2.5}, {1.5, 2.5}}) == Pixels{{6, 2}, {5, 2}, {4, 2}, {3, 2}, {2, 2}});
  CHECK(linePixels(10, 10, {{2.5, 1.5}, {2.5, 6.5}}) == Pixels{{2, 1}, {2, 2}, {2, 3}, {2, 4}, {2, 5}});
  CHECK(linePixels(10, 10, {{2.5, 6.5}, {2.5, 1.5}}) == Pixels{{2, 6}, {2, 5}, {2, 4}, {2, 3}, {2, 2}});
  CHECK(linePixels(10, 10, {{0.5, 0.5}, {4.5, 4.5}}) == Pixels{{0, 0}, {1, 1}, {2, 2}, {3, 3}});
}

TEST_CASE("Lines: an x-major line produces one fragment per column it crosses", "[raster][lines]") {
  Rng rng{17};
  for (int trial = 0; trial < 200; ++trial) {
    const double x0 = rng.uniform(2, 10), y0 = rng.uniform(100, 150), x1 = rng.uniform(40, 60); // stays inside 64 x 256
    const double y1 = y0 + rng.uniform(-0.99, 0.99) * (x1 - x0);
    const Pixels lit = linePixels(64, 256, {{x0, y0}, {x1, y1}});
    std::map<int, int> perColumn;
    for (auto [x, y] : lit) ++perColumn[x];
    INFO("trial " << trial);
    for (auto [x, n] : perColumn) CHECK(n == 1);
    // Columns from the one whose diamond the start leaves to the one before the end's diamond.
    CHECK(static_cast<int>(perColumn.size()) >= static_cast<int>(std::floor(x1) - std::floor(x0)) - 1);
    CHECK(static_cast<int>(perColumn.size()) <= static_cast<int>(std::floor(x1) - std::floor(x0)) + 1);
  }
}

TEST_CASE("Lines: width 3 widens in the minor direction", "[raster][lines]") {
  Pixels expect;
  for (int x = 1; x <= 5; ++x)
    for (int y = 3; y <= 5; ++y) expect.insert({x, y});
  CHECK(linePixels(10, 10, {{1.5, 4.5}, {6.5, 4.5}}, 3.0F) == expect);
}
