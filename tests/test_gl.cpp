// The CPU backend against real OpenGL (llvmpipe here, run with GALLIVM_PERF=no_aos_sampling
// LP_PERF=no_rast_linear as GL-RULES.md prescribes). Geometry first (coverage, primitive ids),
// then shaded styles. These tests fail, never skip, when no GL context can be made.

#include "nprt/reference/compare.hpp"
#include "nprt/reference/embree_visibility.hpp"
#include "nprt/reference/explain.hpp"
#include "nprt/reference/gl_context.hpp"
#include "nprt/reference/gl_renderer.hpp"
#include "nprt/shading/supersample.hpp"
#include "scene_support.hpp"

#include "run_nprt.hpp"

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <sys/wait.h>

using namespace nprt;
using namespace nprt::test;

namespace {
reference::GlContext& gl() {
  // Before the driver loads: float texture filtering and no low-precision linear rasterizer.
  static const bool env = (setenv("GALLIVM_PERF", "no_aos_sampling", 1), setenv("LP_PERF", "no_rast_linear", 1), true);
  (void)env;
  static reference::GlContext context;
  return context;
}

struct Result {
  reference::CompareMetrics m;
  reference::MismatchCounts why;
};

Result compareWithGl(const shading::Scene& s) {
  const raster::Framebuffer a = shading::renderCpu(s);
  const raster::Framebuffer b = reference::renderGl(gl(), s);
  // Mismatches are explained when the pixel centre is within one 1/256-pixel snapping step of an
  // edge (llvmpipe's vertex shader rounds the last bit of a clip coordinate its own way now and
  // then, moving a snapped vertex by one step), or when the two triangles' depths there differ by
  // less than llvmpipe's float depth-plane error (~1e-5 at these sizes; measured: the D24 depths
  // of the two backends differ by at most ~50 steps = 3e-6 on the shared meshes at 512x512).
  return {reference::compareImages(a, b),
          reference::explainMismatches(reference::windowSpaceVertices(s), s.indices, a, b, 1.0 / 256 + 1e-4, 1e-5)};
}
} // namespace

TEST_CASE("GL: a context can be made (llvmpipe here)", "[gl]") {
  INFO("renderer " << gl().renderer() << ", version " << gl().version());
  CHECK(gl().version().find("4.5") != std::string::npos);
}

TEST_CASE("GL: coverage and primitive ids identical on the shared meshes, 8 views", "[gl]") {
  for (const char* mesh : {"horse", "camel", "bunny", "fandisk", "elephant-with-holes", "mesh_with_border"})
    for (auto view : eightViews()) {
      INFO(mesh << " view " << view.first << "," << view.second);
      const Result r = compareWithGl(meshScene(mesh, shading::Style::PrimitiveId, view, 200, 150));
      CHECK(r.m.coveredA > 1000);
      CHECK(r.m.coverageMismatch == 0);
      // Different ids on a covered pixel only at a depth tie or within a snapping step of an edge.
      CHECK(r.why.unexplained == 0);
      CHECK(r.m.primIdMismatch <= r.m.coveredA / 10000 + 2);
    }
}

TEST_CASE("GL: coverage identical on random triangle soups", "[gl]") {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    INFO("seed " << seed);
    const Result r = compareWithGl(soupScene(seed, shading::Style::PrimitiveId, 256, 192, 3000));
    CHECK(r.m.coverageMismatch == 0);
    CHECK(r.why.unexplained == 0);
  }
}

TEST_CASE("GL: every style of the table but hatching within one unit everywhere, identical on 99.9% of pixels",
          "[gl]") {
  for (const shading::StyleInfo& info : shading::styles())
    for (const char* mesh : {"horse", "camel", "fandisk"})
      for (auto view : {std::pair{90.0F, 10.0F}, std::pair{225.0F, 0.0F}, std::pair{315.0F, 60.0F}}) {
        if (info.hatching()) continue; // its own test below
        INFO(info.name << " " << mesh << " view " << view.first << "," << view.second);
        const Result r = compareWithGl(meshScene(mesh, info.style, view, 240, 180));
        CHECK(r.m.coverageMismatch == 0);
        // Pixels where the two pick different triangles (depth ties) may differ by more.
        CHECK(r.m.within1Pixels + r.m.primIdMismatch >= r.m.pixels);
        CHECK(static_cast<double>(r.m.identicalPixels) >= 0.999 * static_cast<double>(r.m.pixels));
      }
}

TEST_CASE("GL: culling, depth functions and polygon offset agree", "[gl]") {
  shading::Scene s = meshScene("camel", shading::Style::Normals, {60, 20}, 200, 150);
  s.state.cull = raster::CullMode::Back;
  Result r = compareWithGl(s);
  CHECK(r.m.coverageMismatch == 0);
  CHECK(r.m.within1Pixels == r.m.pixels);
  s.state.cull = raster::CullMode::Front;
  r = compareWithGl(s);
  CHECK(r.m.coverageMismatch == 0);
  s.state.cull = raster::CullMode::None;
  s.state.depthFunc = raster::DepthFunc::LEqual;
  s.state.offsetFactor = 1.0F, s.state.offsetUnits = 1.0F;
  r = compareWithGl(s);
  CHECK(r.m.coverageMismatch == 0);
  CHECK(r.why.unexplained == 0);
}

TEST_CASE("GL: the report's styles, with and without lines, on the horse and the camel", "[gl]") {
  for (const char* mesh : {"horse", "camel"})
    for (shading::Style style : {shading::Style::ThreeTone, shading::Style::Pencil})
      for (bool lines : {false, true}) {
        INFO(mesh << " " << shading::styleName(style) << (lines ? " with lines" : ""));
        shading::SceneOptions o;
        o.width = 320, o.height = 240;
        o.style = style;
        o.hatching = shading::Hatching::Report;
        o.camera.azimuthDeg = 90, o.camera.elevationDeg = 10;
        o.camera.up = std::string(mesh) == "horse" ? shading::UpAxis::Z : shading::UpAxis::Y;
        if (lines) o.lines = shading::featureEdgeLines();
        const shading::Scene s = shading::makeScene(sharedMesh(mesh), o);
        if (lines) CHECK(!s.linePoints.empty());
        const Result r = compareWithGl(s);
        CHECK(r.m.coverageMismatch == 0);
        if (style == shading::Style::ThreeTone) {
          CHECK(r.m.within1Pixels + r.m.primIdMismatch >= r.m.pixels);
          CHECK(static_cast<double>(r.m.identicalPixels) >= 0.999 * static_cast<double>(r.m.pixels));
        } else { // pencil: trilinear filtering, float on both sides (GALLIVM_PERF=no_aos_sampling)
          CHECK(static_cast<double>(r.m.within1Pixels) >= 0.999 * static_cast<double>(r.m.pixels));
        }
      }
}

TEST_CASE("GL: tonal art map hatching close, at the default distance and far: mip levels from quad derivatives",
          "[gl][tam]") {
  // The LOD comes from dFdxFine / dFdyFine of the coordinate sets on GL and from the CPU's quad
  // derivatives (visibility buffer: the primitive at the quad neighbours); the levels are blended
  // in the shader (styles.glsl). Distances 1.2, 3.66 (the default) and 14.6 reach levels 0 to 5.
  for (const char* mesh : {"horse", "camel"})
    for (float distance : {1.2F, 3.66F, 14.6F}) {
      INFO(mesh << " distance " << distance);
      shading::SceneOptions o;
      o.width = 320, o.height = 240;
      o.style = shading::Style::Pencil;
      o.hatching = shading::Hatching::Tam;
      o.camera.azimuthDeg = 90, o.camera.elevationDeg = 10, o.camera.distance = distance;
      o.lightAzimuthDeg = 70, o.lightElevationDeg = 20;
      o.camera.up = std::string(mesh) == "horse" ? shading::UpAxis::Z : shading::UpAxis::Y;
      const shading::Scene s = shading::makeScene(sharedMesh(mesh), o);
      REQUIRE(s.style == shading::Style::PencilTam);
      const Result r = compareWithGl(s);
      INFO(r.m.within1Pixels << " of " << r.m.pixels << " within 1, " << r.m.identicalPixels << " identical");
      CHECK(r.m.coverageMismatch == 0);
      CHECK(static_cast<double>(r.m.within1Pixels) >= 0.999 * static_cast<double>(r.m.pixels));
    }
  // With lines scaled by distance, through nprt compare, which explains every mismatch (a wide
  // line's edge against the offset mesh, as for every line type below).
  const std::string dir = std::string(NPRT_BINARY_DIR) + "/compare-tam-lines";
  const Run run = runNprt("compare --mesh horse --style pencil --hatching tam --width 400 --height 300 --view 90,10 "
                          "--distance 1.2 --light 70,20 --line-width-scale 3.66 --out " +
                          dir);
  REQUIRE(run.status == 0);
  std::ifstream f(dir + "/report.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  INFO(j["mismatch_pixels"] << " mismatches, " << j["mismatch_line"] << " line");
  CHECK(j["mismatch_unexplained"] == 0);
  CHECK(j["within1_share"].get<double>() >= 0.999);
  CHECK(j["scene"]["hatching"] == "tam");
}

TEST_CASE("GL: every line type on both backends, every mismatch explained", "[gl][lines]") {
  // Contours, suggestive contours, ridges and valleys are segments like the mesh-edge lines: both
  // backends draw them by the same line rules. Each mismatch is classed by nprt compare (line:
  // where polygon offset and the line's parallelogram decide differently).
  for (const char* mesh : {"horse", "bunny", "fandisk"}) {
    INFO(mesh);
    const std::string dir = std::string(NPRT_BINARY_DIR) + "/compare-lines-" + mesh;
    const Run r = runNprt(std::string("compare --mesh ") + mesh +
                          " --style three-tone --width 400 --height 300 --view 60,15 --lines "
                          "silhouette,boundary,crease,contour,suggestive,ridge,valley,apparent-ridge --out " +
                          dir);
    REQUIRE(r.status == 0);
    std::ifstream f(dir + "/report.json");
    const nlohmann::json j = nlohmann::json::parse(f);
    INFO(j["mismatch_pixels"] << " mismatches, " << j["mismatch_line"] << " line");
    CHECK(j["coverage_mismatch"] == 0);
    CHECK(j["mismatch_unexplained"] == 0);
    CHECK(j["mismatch_pixels"].get<int>() <= 4);
    CHECK(j["within1_share"].get<double>() >= 0.999);
  }
}

TEST_CASE("nprt compare: report.json's counts add up, each mismatch listed and classed, thresholds exit 3",
          "[gl][cli]") {
  // Here, not in test_cli: it needs OpenGL, whose driver leaks are not ours (.ci/run runs the
  // gl label without LeakSanitizer). The horse with lines from behind: two pixels where the lines and llvmpipe's
  // polygon offset disagree (line pixels), none elsewhere.
  const std::string dir = std::string(NPRT_BINARY_DIR) + "/compare-thresholds";
  const std::string scene =
      "compare --mesh horse --style three-tone --width 1024 --height 768 --view 225,0 --out " + dir;
  const Run r = runNprt(scene + " --fail-coverage 0", true);
  CHECK(r.out.find("nprt: compare: cpu vs gl, 1024x768: ") != std::string::npos);
  std::ifstream f(dir + "/report.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  const std::size_t n = j["mismatch_pixels"];
  // Mesa 22.3.6's llvmpipe gives 2; the exit status is checked against whatever the count is.
  CHECK(r.status == (n > 0 ? 3 : 0));
  CHECK((r.out.find("more than --fail-coverage 0") != std::string::npos) == (n > 0));
  CHECK(n == j["coverage_mismatch"].get<std::size_t>() + j["primid_mismatch"].get<std::size_t>());
  CHECK(n == j["mismatch_at_edge"].get<std::size_t>() + j["mismatch_depth_tie"].get<std::size_t>() +
                 j["mismatch_line"].get<std::size_t>() + j["mismatch_unexplained"].get<std::size_t>());
  CHECK(j["mismatches"].size() == n);
  CHECK(j["identical_share"].is_number());
  // Depth: counted where both show the same primitive, so the largest difference there is above 2
  // steps exactly when some pixel is counted.
  CHECK((j["depth_mismatch"].get<std::size_t>() > 0) == (j["depth_max_steps"].get<long>() > 2));
  CHECK(j["depth_mismatch"].get<std::size_t>() <=
        j["covered_cpu"].get<std::size_t>() - j["primid_mismatch"].get<std::size_t>());
  CHECK(j["command"].get<std::string>().find("nprt compare --mesh horse") == 0);
  CHECK(j["scene"]["up"] == "z"); // the horse's sidecar
  CHECK(j["scene"]["view"] == "225,0");
  CHECK(j["view"] == "225,0");
  for (const auto& m : j["mismatches"]) {
    CHECK(m["x"].get<int>() >= 0);
    CHECK(m["y"].get<int>() < 768);
    CHECK(m["cpu"].size() == 4);
    CHECK(m["gl"].size() == 4);
    CHECK((m["class"] == "edge" || m["class"] == "depth-tie" || m["class"] == "line" || m["class"] == "unexplained"));
  }
  CHECK(runNprt(scene + " --fail-coverage " + std::to_string(n)).status == 0);
  CHECK(runNprt(scene + " --fail-within1 1").status == (j["within1_share"].get<double>() < 1 ? 3 : 0));
  const Run unexplained = runNprt(scene + " --fail-unexplained", true);
  CHECK(unexplained.status ==
        (j["mismatch_unexplained"].get<std::size_t>() + j["unit_unexplained"].get<std::size_t>() > 0 ? 3 : 0));
  // The one-unit pixels: the traced ones are ties or unexplained, none counted twice.
  CHECK(j["unit_traced"].get<std::size_t>() ==
        j["unit_rounding_tie"].get<std::size_t>() + j["unit_unexplained"].get<std::size_t>());
  CHECK(j["unit_texture_filter"].get<std::size_t>() + j["unit_traced"].get<std::size_t>() <=
        j["unit_pixels"].get<std::size_t>());
  CHECK(j["unit_traced"].get<std::size_t>() <= 32);
}

TEST_CASE("nprt compare: every one-unit pixel of the normals style traced is a rounding tie", "[gl][cli]") {
  // The normals style samples no texture: its one-unit pixels (a few in 10^5) are float values on a
  // rounding boundary, k + 1/2 units within 0.01 (traced through nprt's pipeline).
  const std::string dir = std::string(NPRT_BINARY_DIR) + "/compare-unit";
  const Run r = runNprt("compare --mesh camel --style normals --width 800 --height 600 --view 0,0 --out " + dir);
  REQUIRE(r.status == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j["unit_pixels"].get<std::size_t>() > 0); // 4 on llvmpipe 22.3.6 here
  CHECK(j["unit_texture_filter"] == 0);
  CHECK(j["unit_traced"].get<std::size_t>() == std::min<std::size_t>(j["unit_pixels"].get<std::size_t>(), 32));
  CHECK(j["unit_rounding_tie"] == j["unit_traced"]);
  CHECK(j["unit_unexplained"] == 0);
}

TEST_CASE("nprt compare: the page's --debug-pixel command is the compare's own, as a render", "[gl][cli]") {
  const std::string dir = std::string(NPRT_BINARY_DIR) + "/compare-command";
  REQUIRE(runNprt("--threads 1 compare --mesh eight --width 64 --height 48 --out=" + dir +
                  " --fail-within1 0 --fail-unexplained --style 'three-tone' --backends cpu,gl --view 30,10")
              .status == 0);
  std::ifstream f(dir + "/report.html");
  const std::string page((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  // Global options kept, --out, --backends and the thresholds dropped, the pixel a placeholder.
  CHECK(page.find("CMD = \"nprt --threads 1 render --mesh eight --width 64 --height 48 --style three-tone --view "
                  "30,10 --debug-pixel {X},{Y} --backend gl --out pixel.png\"") != std::string::npos);
  for (const char* file : {"cpu.png", "gl.png", "diff.png", "overlay.png", "report.json"})
    CHECK(std::filesystem::exists(dir + "/" + file));
}

TEST_CASE("GL: backgrounds, signed up axes and rotations agree with the CPU backend", "[gl]") {
  struct Case {
    shading::Style style;
    std::optional<glm::vec4> background;
    shading::UpAxis up;
    glm::vec3 rotate;
  };
  const glm::vec4 blue(0.2F, 0.4F, 0.6F, 1.0F);
  for (const Case& c : {Case{shading::Style::ThreeTone, glm::vec4(0.0F), shading::UpAxis::NegY, {0, 0, 0}},
                        Case{shading::Style::Normals, blue, shading::UpAxis::Z, {90, 0, 30}},
                        Case{shading::Style::Gooch, std::nullopt, shading::UpAxis::NegX, {0, -45, 0}}}) {
    INFO(shading::styleName(c.style) << " up " << shading::upAxisName(c.up));
    shading::SceneOptions o;
    o.width = 240, o.height = 180, o.style = c.style;
    o.camera.azimuthDeg = 60, o.camera.elevationDeg = 15;
    o.camera.up = c.up, o.rotateDeg = c.rotate, o.background = c.background;
    const shading::Scene s = shading::makeScene(sharedMesh("camel"), o);
    const Result r = compareWithGl(s);
    CHECK(r.m.coverageMismatch == 0);
    CHECK(r.m.within1Pixels + r.m.primIdMismatch >= r.m.pixels);
    CHECK(static_cast<double>(r.m.identicalPixels) >= 0.999 * static_cast<double>(r.m.pixels));
    // Where nothing is drawn both hold the background exactly.
    const raster::Framebuffer a = shading::renderCpu(s), b = reference::renderGl(gl(), s);
    const glm::vec4 bg = c.background.value_or(glm::vec4(shading::styleInfo(c.style).npr() ? 1.0F : 0.0F));
    const raster::Rgba8 want{static_cast<std::uint8_t>(bg.r * 255 + 0.5F), static_cast<std::uint8_t>(bg.g * 255 + 0.5F),
                             static_cast<std::uint8_t>(bg.b * 255 + 0.5F),
                             static_cast<std::uint8_t>(bg.a * 255 + 0.5F)};
    std::size_t empty = 0, wrong = 0;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x)
        if (a.primitiveId(x, y) == raster::kNoPrimitive) {
          ++empty;
          wrong += !(a.colour(x, y) == want) + !(b.colour(x, y) == want);
        }
    CHECK(empty > 1000);
    CHECK(wrong == 0);
  }
}

TEST_CASE("GL: the orthographic camera agrees with the CPU backend, lines included", "[gl]") {
  for (const shading::Style style : {shading::Style::Normals, shading::Style::ThreeTone, shading::Style::Pencil})
    for (const char* mesh : {"horse", "camel"}) {
      INFO(shading::styleName(style) << " " << mesh);
      shading::SceneOptions o;
      o.width = 240, o.height = 180, o.style = style;
      o.camera.azimuthDeg = 90, o.camera.elevationDeg = 10;
      o.camera.up = std::string(mesh) == "horse" ? shading::UpAxis::Z : shading::UpAxis::Y;
      o.camera.projection = shading::Projection::Orthographic;
      if (style == shading::Style::ThreeTone) o.lines = shading::featureEdgeLines();
      const shading::Scene s = shading::makeScene(sharedMesh(mesh), o);
      if (o.lines.any()) CHECK(!s.linePoints.empty());
      const Result r = compareWithGl(s);
      CHECK(r.m.coverageMismatch == 0);
      if (style == shading::Style::Pencil) { // the map's trilinear filtering, float on both sides
        CHECK(static_cast<double>(r.m.within1Pixels) >= 0.999 * static_cast<double>(r.m.pixels));
      } else {
        CHECK(r.m.within1Pixels + r.m.primIdMismatch >= r.m.pixels);
        CHECK(static_cast<double>(r.m.identicalPixels) >= 0.999 * static_cast<double>(r.m.pixels));
      }
    }
}

TEST_CASE("GL: nprt render --backend gl --supersample 3 writes a W x H image", "[gl]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(NPRT_BINARY_DIR) / "supersample-gl";
  fs::create_directories(dir);
  const fs::path out = dir / "gl.png";
  const Run r = runNprt("render --mesh camel --style three-tone --width 120 --height 90 --supersample 3 --backend gl "
                        "--out " +
                            out.string(),
                        true);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("120x90 (3x3 samples a pixel)") != std::string::npos);
  // The PNG's IHDR (PNG spec 11.2.2): width and height, big-endian, at bytes 16 and 20.
  std::ifstream f(out, std::ios::binary);
  std::array<unsigned char, 24> head{};
  REQUIRE(f.read(reinterpret_cast<char*>(head.data()), head.size()));
  auto be32 = [&](int at) { return head[at] << 24 | head[at + 1] << 16 | head[at + 2] << 8 | head[at + 3]; };
  CHECK(be32(16) == 120);
  CHECK(be32(20) == 90);
}

TEST_CASE("GL: supersampled scenes agree with the CPU backend, sample for sample and resolved", "[gl]") {
  for (const shading::Style style : {shading::Style::ThreeTone, shading::Style::Pencil, shading::Style::Normals})
    for (const raster::CullMode cull : {raster::CullMode::None, raster::CullMode::Back}) {
      INFO(shading::styleName(style) << " cull " << (cull == raster::CullMode::Back ? "back" : "none"));
      shading::SceneOptions o;
      o.width = 160, o.height = 120, o.style = style, o.cull = cull, o.supersample = 2;
      o.camera.azimuthDeg = 90, o.camera.elevationDeg = 10;
      o.camera.up = shading::UpAxis::Z;
      if (style != shading::Style::Normals) o.lines = shading::featureEdgeLines();
      const shading::Scene s = shading::makeScene(sharedMesh("horse"), o);
      const Result r = compareWithGl(s); // the 320 x 240 samples
      CHECK(r.m.coverageMismatch == 0);
      CHECK(static_cast<double>(r.m.within1Pixels) >= 0.999 * static_cast<double>(r.m.pixels));
      const raster::Framebuffer a = shading::resolveSupersample(shading::renderCpu(s), 2);
      const raster::Framebuffer b = shading::resolveSupersample(reference::renderGl(gl(), s), 2);
      REQUIRE(a.width() == 160);
      std::size_t within1 = 0;
      for (std::size_t i = 0; i < a.colours().size(); ++i) {
        int d = 0;
        for (int k = 0; k < 4; ++k) d = std::max(d, std::abs(a.colours()[i][k] - b.colours()[i][k]));
        within1 += d <= 1;
      }
      CHECK(static_cast<double>(within1) >= 0.999 * static_cast<double>(a.colours().size()));
    }
}

TEST_CASE("GL: 4x multisampling at llvmpipe's sample positions", "[gl][msaa]") {
  (void)gl();
  shading::SceneOptions o;
  o.width = 64, o.height = 48, o.samples = 4, o.style = shading::Style::Normals;
  const shading::Scene s = shading::makeScene(sharedMesh("fandisk"), o);
  reference::GlRenderer r;
  r.upload(s);
  r.draw(s);
  const std::vector<std::array<float, 2>> p = r.samplePositions();
  REQUIRE(p.size() == 4);
  for (std::size_t k = 0; k < 4; ++k) {
    INFO("sample " << k << " at " << p[k][0] << ", " << p[k][1]);
    CHECK(p[k][0] * 256.0F == static_cast<float>(raster::kSamplePositions4[k].x));
    CHECK(p[k][1] * 256.0F == static_cast<float>(raster::kSamplePositions4[k].y));
  }
}

TEST_CASE("GL: 4x multisampled scenes agree with the CPU backend, sample for sample and resolved", "[gl][msaa]") {
  // Per sample: coverage identical; the same primitive, but where lines are drawn over the mesh
  // (LEQUAL against its polygon offset) and the two backends' float depths put a line and the
  // mesh within llvmpipe's float depth-plane error (1e-5, as compareWithGl) of each other
  // (a line-over-mesh depth tie). Resolved: within one
  // unit on 99.9% of pixels, and the CPU's resolve of GL's own samples is GL's blit exactly.
  constexpr double kTieD24 = 1e-5 * raster::kD24Max;
  for (const char* mesh : {"horse", "camel", "fandisk"})
    for (const shading::StyleInfo& info : shading::styles())
      for (const raster::CullMode cull : {raster::CullMode::None, raster::CullMode::Back}) {
        INFO(mesh << " " << info.name << " cull " << (cull == raster::CullMode::Back ? "back" : "none"));
        shading::SceneOptions o;
        o.width = 200, o.height = 150, o.style = info.style, o.cull = cull, o.samples = 4;
        o.camera.azimuthDeg = 90, o.camera.elevationDeg = 10;
        o.camera.up = std::string(mesh) == "horse" ? shading::UpAxis::Z : shading::UpAxis::Y;
        if (info.style == shading::Style::ThreeTone || info.hatching()) o.lines = shading::featureEdgeLines();
        const shading::Scene s = shading::makeScene(sharedMesh(mesh), o);
        const std::vector<raster::Framebuffer> a = shading::renderCpuSamples(s);
        const std::vector<raster::Framebuffer> b = reference::renderGlSamples(gl(), s);
        REQUIRE(a.size() == 4);
        REQUIRE(b.size() == 4);
        // Where a sample shows a line on one backend and not on the other: the line's window depth
        // there (the projection onto the segment, as both backends interpolate a multisampled line).
        const std::vector<raster::Framebuffer> meshOnly = [&] {
          shading::Scene m = s;
          m.linePoints.clear();
          return shading::renderCpuSamples(m);
        }();
        const glm::mat4 mvp = s.camera.projection * s.camera.view;
        auto lineDepthAt = [&](std::uint32_t line, double sx, double sy) {
          glm::dvec3 w[2];
          for (int e = 0; e < 2; ++e) {
            const glm::vec4 c = mvp * glm::vec4(s.linePoints[2 * line + e], 1.0F);
            w[e] = {(c.x / c.w + 1.0) * 0.5 * s.width, (c.y / c.w + 1.0) * 0.5 * s.height, (c.z / c.w + 1.0) * 0.5};
          }
          const glm::dvec2 d(w[1] - w[0]);
          const double t = glm::dot(glm::dvec2(sx, sy) - glm::dvec2(w[0]), d) / glm::dot(d, d);
          return (w[0].z + t * (w[1].z - w[0].z)) * raster::kD24Max;
        };
        std::vector<std::uint8_t> tied(a[0].colours().size(), 0); // a pixel with a tie in any sample
        for (std::size_t k = 0; k < 4; ++k) {
          INFO("sample " << k);
          const reference::CompareMetrics m = reference::compareImages(a[k], b[k]);
          CHECK(m.coveredA > 1000);
          CHECK(m.coverageMismatch == 0);
          std::size_t ties = 0, unexplained = 0;
          for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x) {
              if (a[k].primitiveId(x, y) == b[k].primitiveId(x, y)) continue;
              const std::uint32_t mesh = meshOnly[k].primitiveId(x, y);
              const std::uint32_t line =
                  a[k].primitiveId(x, y) != mesh ? a[k].primitiveId(x, y) : b[k].primitiveId(x, y);
              const double sx = x + raster::kSamplePositions4[k].x / 256.0,
                           sy = y + raster::kSamplePositions4[k].y / 256.0;
              const bool tie = !s.linePoints.empty() && mesh != raster::kNoPrimitive && line != mesh &&
                               2 * std::size_t{line} + 1 < s.linePoints.size() &&
                               std::abs(lineDepthAt(line, sx, sy) - double(a[k].depthBits(x, y))) <= kTieD24;
              (tie ? ties : unexplained) += 1;
              tied[a[k].index(x, y)] |= tie;
            }
          INFO(ties << " line-over-mesh depth ties");
          CHECK(unexplained <= m.coveredA / 10000 + 2);
          CHECK(static_cast<double>(m.within1Pixels + ties) >= 0.999 * static_cast<double>(m.pixels));
        }
        const raster::Framebuffer gla = reference::renderGl(gl(), s);
        const raster::Framebuffer own = shading::resolveMultisample(b);
        std::size_t differ = 0;
        for (std::size_t i = 0; i < own.colours().size(); ++i) differ += own.colours()[i] != gla.colours()[i];
        CHECK(differ == 0);
        const raster::Framebuffer cpu = shading::resolveMultisample(a);
        std::size_t within1 = 0;
        for (std::size_t i = 0; i < cpu.colours().size(); ++i) {
          int d = 0;
          for (int c = 0; c < 4; ++c) d = std::max(d, std::abs(cpu.colours()[i][c] - gla.colours()[i][c]));
          within1 += d <= 1 || tied[i];
        }
        CHECK(static_cast<double>(within1) >= 0.999 * static_cast<double>(cpu.colours().size()));
      }
}

TEST_CASE("nprt compare --samples 4: per-sample coverage in report.json, resolved images within one unit",
          "[gl][msaa][cli]") {
  const std::string dir = std::string(NPRT_BINARY_DIR) + "/compare-msaa";
  const Run run = runNprt("compare --mesh camel --style three-tone --width 240 --height 180 --samples 4 --out " + dir);
  REQUIRE(run.status == 0);
  std::ifstream f(dir + "/report.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  CHECK(j["scene"]["samples"] == 4);
  REQUIRE(j["sample_coverage_mismatch"].size() == 4);
  for (const auto& n : j["sample_coverage_mismatch"]) CHECK(n == 0);
  CHECK(j["coverage_mismatch"] == 0);
  CHECK(j["within1_share"].get<double>() >= 0.999);
}
