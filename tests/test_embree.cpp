// The rasterizer's visibility against Embree ray casts through every pixel centre, on the
// rasterizer's own (snapped, window-space) geometry: coverage and primitive ids agree except
// where a pixel centre lies within float distance of an edge or two triangles tie in depth.

#include "nprt/reference/compare.hpp"
#include "nprt/reference/embree_visibility.hpp"
#include "nprt/reference/explain.hpp"
#include "nprt/reference/line_visibility.hpp"
#include "scene_support.hpp"

#include <catch2/catch.hpp>

using namespace nprt;
using namespace nprt::test;

TEST_CASE("Embree: primitive ids agree with ray casts on the shared meshes, 8 views", "[embree]") {
  std::size_t covered = 0, mismatched = 0;
  for (const char* mesh : {"horse", "camel", "bunny", "fandisk", "elephant-with-holes", "mesh_with_border"})
    for (auto view : eightViews()) {
      INFO(mesh << " view " << view.first << "," << view.second);
      const shading::Scene s = meshScene(mesh, shading::Style::PrimitiveId, view, 320, 240);
      const raster::Framebuffer a = shading::renderCpu(s);
      const std::vector<glm::vec3> window = reference::windowSpaceVertices(s);
      const raster::Framebuffer b = reference::EmbreeScene(window, s.indices).primitiveIdImage(s.width, s.height);
      const reference::CompareMetrics m = reference::compareImages(a, b);
      // Edge tolerance: Embree's float edge tests at coordinates below 512 px err by < 1e-4 px.
      const reference::MismatchCounts why = reference::explainMismatches(window, s.indices, a, b, 1e-3, 1e-6);
      CHECK(why.unexplained == 0);
      covered += m.coveredA;
      mismatched += m.primIdMismatch + m.coverageMismatch;
    }
  INFO(mismatched << " of " << covered << " covered pixels differ");
  CHECK(static_cast<double>(mismatched) <=
        1e-4 * static_cast<double>(covered) * 3); // docs/guides/fidelity.md: 99.99% at 1080p
}

TEST_CASE("Embree: random triangle soups", "[embree]") {
  for (std::uint64_t seed : {7u, 8u}) {
    const shading::Scene s = soupScene(seed, shading::Style::PrimitiveId, 256, 192, 3000);
    const raster::Framebuffer a = shading::renderCpu(s);
    const std::vector<glm::vec3> window = reference::windowSpaceVertices(s);
    const raster::Framebuffer b = reference::EmbreeScene(window, s.indices).primitiveIdImage(s.width, s.height);
    CHECK(reference::explainMismatches(window, s.indices, a, b, 1e-3, 1e-6).unexplained == 0);
  }
}

TEST_CASE("Line visibility: Embree ray casts agree with the depth buffer", "[embree][lines]") {
  for (const char* mesh : {"horse", "camel", "fandisk"}) {
    shading::SceneOptions o;
    o.width = 640, o.height = 480;
    o.style = shading::Style::ThreeTone; // never black: black pixels are line pixels
    o.camera.azimuthDeg = 90, o.camera.elevationDeg = 10;
    o.camera.up = std::string(mesh) == "horse" ? shading::UpAxis::Z : shading::UpAxis::Y;
    o.lines = shading::featureEdgeLines();
    shading::Scene s = shading::makeScene(sharedMesh(mesh), o);
    const raster::Framebuffer depth = shading::renderCpu(s);
    const reference::LineVisibilityStats st = reference::applyEmbreeLineVisibility(s);
    const raster::Framebuffer rays = shading::renderCpu(s);
    std::size_t both = 0, either = 0;
    for (std::size_t i = 0; i < depth.colours().size(); ++i) {
      const bool a = depth.colours()[i] == raster::Rgba8{0, 0, 0, 255},
                 b = rays.colours()[i] == raster::Rgba8{0, 0, 0, 255};
      both += a && b;
      either += a || b;
    }
    const double iou = static_cast<double>(both) / static_cast<double>(either);
    INFO(mesh << ": " << st.visiblePieces << " of " << st.pieces << " pieces visible; line pixels IoU " << iou);
    CHECK(st.visiblePieces > 0);
    CHECK(st.visiblePieces < st.pieces);
    // Measured 0.967 (horse), 0.987 (camel), 0.982 (fandisk) with the mesh's polygon offset factor
    // 1.5 x the line width (scene.cpp); 0.815 / 0.835 / 0.974 with factor 1, where the inner half
    // of the 2-pixel silhouette lines failed the depth test. A regression guard.
    CHECK(iou > 0.95);
  }
}

TEST_CASE("Mismatch classes: a line the other image draws a line width off is a line pixel, by id and colour",
          "[embree][compare]") {
  // Framebuffers of 8 x 8 with primitive ids: a (the CPU) shows triangle 0 at (3, 3), b (the other
  // backend) line 5 there in black; the lines alone draw line 5 in black at (3, 5), two pixels up.
  const std::vector<glm::vec3> window = {{0, 0, 0.5F}, {8, 0, 0.5F}, {0, 8, 0.5F}};
  const std::vector<std::uint32_t> indices = {0, 1, 2};
  raster::Framebuffer a(8, 8, raster::DepthFormat::D24, true), b(8, 8, raster::DepthFormat::D24, true),
      lines(8, 8, raster::DepthFormat::D24, true);
  auto put = [](raster::Framebuffer& f, int x, int y, std::uint32_t id, raster::Rgba8 c) {
    f.primitiveIdStorage()[f.index(x, y)] = id;
    f.colour(x, y) = c;
  };
  const raster::Rgba8 black{0, 0, 0, 255}, grey{90, 90, 90, 255}, tone{217, 140, 64, 255};
  put(a, 3, 3, 0, tone);
  put(b, 3, 3, 5, black);
  auto classOf = [&](int width) {
    const auto m = reference::classifyMismatches(window, indices, a, b, 1e-3, 1e-6, &lines, width);
    REQUIRE(m.size() == 1);
    return m[0].why;
  };
  put(lines, 3, 5, 5, black);
  CHECK(classOf(2) == reference::Mismatch::Line);
  CHECK(classOf(1) == reference::Mismatch::Unexplained); // farther than the line's width
  put(lines, 3, 5, 5, grey);
  CHECK(classOf(2) == reference::Mismatch::Unexplained); // another colour: not that line
  put(lines, 3, 5, 6, black);
  CHECK(classOf(2) == reference::Mismatch::Unexplained); // another line
}
