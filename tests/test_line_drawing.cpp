// Line drawings' visibility: quantitative invisibility under a stack of sheets, and the vector
// drawing's paths (chained, split where QI changes, closed where a loop stays visible).

#include "nprt/reference/embree_visibility.hpp"
#include "nprt/reference/line_drawing.hpp"
#include "nprt/reference/stroke_widths.hpp"

#include <catch2/catch.hpp>

#include <glm/gtc/matrix_transform.hpp>

using namespace nprt;
using preprocess::LineType;

namespace {

/// A square [-1, 1]^2 at z = 0 (whose boundary is the line) under three sheets at z = 0.2, 0.4,
/// 0.6, sheet j covering x < a_j = 0.5, 0, -0.5 (and all of y): a point of the square at x lies
/// behind as many sheets as there are a_j > x. The eye is straight above, far out.
struct Stack {
  shading::Scene scene;
  static constexpr float a[3] = {0.5F, 0.0F, -0.5F};
  static int sheetsAbove(float x) { return (x < a[0]) + (x < a[1]) + (x < a[2]); }
};

Stack stack() {
  Stack st;
  shading::Scene& s = st.scene;
  auto quad = [&](float x0, float x1, float y0, float y1, float z) {
    const auto base = static_cast<std::uint32_t>(s.positions.size());
    s.positions.insert(s.positions.end(), {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}});
    s.indices.insert(s.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  };
  quad(-1, 1, -1, 1, 0);
  for (int j = 0; j < 3; ++j) quad(-3, Stack::a[j], -3, 3, 0.2F * static_cast<float>(j + 1));
  s.width = s.height = 400;
  s.camera.eye = {0, 0, 20};
  s.camera.view = glm::lookAt(s.camera.eye, glm::vec3(0), glm::vec3(0, 1, 0));
  s.camera.projection = glm::perspective(glm::radians(8.0F), 1.0F, 1.0F, 40.0F);
  // The square's boundary as four segments, keyed by corner so that they chain into one loop.
  const glm::vec3 c[4] = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  for (std::uint64_t k = 0; k < 4; ++k) {
    s.lineSegments.points.push_back(c[k]), s.lineSegments.points.push_back(c[(k + 1) % 4]);
    s.lineSegments.types.push_back(LineType::Boundary);
    s.lineSegments.ends.push_back({k, (k + 1) % 4});
  }
  return st;
}

} // namespace

TEST_CASE("quantitative invisibility: a point behind exactly k sheets has QI k", "[lines]") {
  const Stack st = stack();
  const reference::EmbreeScene embree(st.scene.positions, st.scene.indices);
  std::vector<glm::vec3> from, to;
  std::vector<int> expected;
  for (float x = -0.95F; x < 1.0F; x += 0.1F)
    for (const float y : {-0.5F, 0.3F}) {
      from.push_back({x, y, 1e-3F});
      to.push_back(st.scene.camera.eye);
      // Along the ray to the eye x shrinks by z / 20 at most 3%: every x here is 0.05 from an edge.
      expected.push_back(Stack::sheetsAbove(x));
    }
  std::vector<std::uint8_t> qi;
  embree.crossingCounts(from, to, reference::kMaxQi, qi);
  for (std::size_t i = 0; i < qi.size(); ++i) {
    INFO("x " << from[i].x << ", y " << from[i].y);
    CHECK(qi[i] == expected[i]);
  }
  // The cap holds.
  embree.crossingCounts(from, to, 2, qi);
  for (std::size_t i = 0; i < qi.size(); ++i) CHECK(qi[i] == std::min(expected[i], 2));
}

TEST_CASE("the drawing splits a loop where QI changes and gives each piece its QI", "[lines]") {
  const Stack st = stack();
  reference::LineDrawingOptions o;
  o.hidden = true;
  o.smoothing = 0;
  const reference::LineDrawing d = reference::drawLines(st.scene, o);
  CHECK(d.chains == 1);
  CHECK(d.closedChains == 1);
  // The loop crosses x = 0.5, 0, -0.5 on its top and bottom edges: 6 changes, 6 pieces, whose QI
  // is the number of sheets over their middle; the right edge (x = 1) is visible.
  REQUIRE(d.paths.size() == 6);
  const glm::mat4 inverse = glm::inverse(st.scene.camera.projection * st.scene.camera.view);
  int visible = 0;
  for (const auto& p : d.paths) {
    CHECK(!p.closed);
    const glm::vec2 m = 0.5F * (p.points[0] + p.points[1]); // its first piece's middle
    // Back to the plane z = 0: the ray through the pixel, from near to far.
    const glm::vec2 ndc(m.x / 200.0F - 1.0F, 1.0F - m.y / 200.0F);
    const glm::vec4 n = inverse * glm::vec4(ndc, -1, 1), f = inverse * glm::vec4(ndc, 1, 1);
    const glm::vec3 a = glm::vec3(n) / n.w, b = glm::vec3(f) / f.w;
    const glm::vec3 q = a + (0 - a.z) / (b.z - a.z) * (b - a);
    INFO("path through (" << q.x << ", " << q.y << ")");
    CHECK(p.qi == Stack::sheetsAbove(q.x));
    visible += p.qi == 0;
  }
  CHECK(visible == 1);
  // Without hidden lines only the visible piece is left; with nothing in front, the loop is closed.
  o.hidden = false;
  CHECK(reference::drawLines(st.scene, o).paths.size() == 1);
  Stack open = stack();
  open.scene.positions.resize(4);
  open.scene.indices.resize(6);
  const reference::LineDrawing whole = reference::drawLines(open.scene, o);
  REQUIRE(whole.paths.size() == 1);
  CHECK(whole.paths[0].closed);
  CHECK(whole.paths[0].points.size() >= 4);
}

TEST_CASE("Stroke widths: uniform, by depth and by curvature, relative to the median path, clamped to 0.5 .. 2 x",
          "[lines]") {
  // Five paths whose mean eye distances are 1, 2, 4, 8 and 16 (median 4) and whose curvatures
  // are 10, 5, 20, 80, 1 (median 10).
  reference::LineDrawing d;
  const float depths[5] = {1, 2, 4, 8, 16}, curvatures[5] = {10, 5, 20, 80, 1};
  for (int i = 0; i < 5; ++i) {
    reference::DrawnPath p;
    p.depths = {depths[i] - 0.5F, depths[i] + 0.5F}; // their mean
    p.curvature = curvatures[i];
    d.paths.push_back(p);
  }
  using reference::LineWidths;
  CHECK(reference::strokeWidths(d, LineWidths::Uniform, 1.5F) == std::vector<float>(5, 1.5F));
  // Nearer wider: median / depth, so 4, 2, 1, 0.5, 0.25 -> clamped to 2, 2, 1, 0.5, 0.5.
  CHECK(reference::strokeWidths(d, LineWidths::Depth, 1.5F) == std::vector<float>{3.0F, 3.0F, 1.5F, 0.75F, 0.75F});
  // More curved wider: curvature / median, so 1, 0.5, 2, 8, 0.1 -> 1, 0.5, 2, 2, 0.5.
  CHECK(reference::strokeWidths(d, LineWidths::Curvature, 2.0F) == std::vector<float>{2.0F, 1.0F, 4.0F, 4.0F, 1.0F});
  CHECK(reference::strokeWidths(reference::LineDrawing{}, LineWidths::Depth, 1.0F).empty());
}
