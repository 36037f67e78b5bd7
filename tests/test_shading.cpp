// The styles: the hatch texture's construction, three-tone's three tones, pencil's monotone tone,
// lines drawn where the feature edges are, and the pixel trace of --debug-pixel.

#include "../shading/src/style_math.hpp" // the styles' GLSL compiled as C++, the module's own test
#include "nprt/core/error.hpp"
#include "nprt/core/random.hpp"
#include "nprt/preprocess/icosphere.hpp"
#include "nprt/raster/simd.hpp"
#include "nprt/raster/trace.hpp"
#include "nprt/shading/hatch_texture.hpp"
#include "nprt/shading/supersample.hpp"
#include "scene_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <set>

using namespace nprt;
using namespace nprt::test;

namespace {
// The colour of a fragment function f whose varyings struct is V, over random varyings and over
// zeros, at random fragments: the same bits when the function reads none of them.
template <class V, class F> bool colourIgnoresVaryings(F f, SplitMix64& rng) {
  static_assert(sizeof(V) % sizeof(float) == 0);
  for (int i = 0; i < 200; ++i) {
    float values[sizeof(V) / sizeof(float)];
    for (float& x : values) x = static_cast<float>(rng.uniform(-10, 10));
    V random, zero{};
    std::memcpy(&random, values, sizeof random);
    const shading::glsl::Fragment frag{glm::vec3(rng.uniform(0, 800), rng.uniform(0, 600), rng.uniform()),
                                       static_cast<unsigned>(rng.next() % 100000), rng.uniform() < 0.5};
    const glm::vec4 a = f(random, frag), b = f(zero, frag);
    if (std::memcmp(&a, &b, sizeof a) != 0) return false;
  }
  return true;
}

template <unsigned Flags, class V, class F> int checkIfFlagged(const char* name, F f, SplitMix64& rng) {
  if constexpr ((Flags & shading::kNoVaryings) != 0) {
    INFO(name);
    CHECK(colourIgnoresVaryings<V>(f, rng));
    return 1;
  }
  return 0;
}
} // namespace

// (The CPU backend never interpolates the varyings of a style flagged kNoVaryings.)
TEST_CASE("Styles flagged kNoVaryings: the colour is the same whatever the varyings", "[shading][styles]") {
  SplitMix64 rng{77};
  const shading::glsl::Uniforms u{
      glm::mat4(1.0F), glm::mat3(1.0F), glm::vec3(1, 2, 3), glm::vec3(0.8F, 0.5F, 0.2F), 256.0F, 0.75F};
  const shading::glsl::Textures t{};
  int flagged = 0;
  using namespace nprt::shading; // the table's flags
  // A generic lambda per entry, called only for the flagged styles (checkIfFlagged): the
  // derivative styles' functions take more arguments.
#define NPRT_CHECK_STYLE(e, name, varyings, vertex, fragment, flags)                                                   \
  flagged += checkIfFlagged<(flags), glsl::varyings>(                                                                  \
      name, [&](const auto& v, const auto& f) { return glsl::fragment##Fragment(v, u, t, f); }, rng);
  NPRT_STYLES(NPRT_CHECK_STYLE)
#undef NPRT_CHECK_STYLE
  CHECK(flagged == 3); // depth, primid, flat
}

TEST_CASE("Hatch texture: the report's line counts, nested layers, the lightest empty", "[shading][hatch]") {
  const shading::HatchTextureParams p{256, 6, 42};
  const raster::Texture t = shading::makeHatchTexture(p);
  const auto& texels = t.level(0).texels;
  std::vector<std::set<int>> rows(6);
  for (int z = 0; z < 6; ++z)
    for (int y = 0; y < 256; ++y) {
      const std::uint8_t* row = &texels[(static_cast<std::size_t>(z) * 256 + y) * 256];
      const bool black = row[0] == 0;
      for (int x = 0; x < 256; ++x) REQUIRE(row[x] == (black ? 0 : 255)); // full-width lines only
      if (black) rows[z].insert(y);
    }
  // Counted from the lightest (z = 5, p = 1): 0, 32, 96, 192, then capped at 256.
  const int expected[6] = {256, 256, 192, 96, 32, 0};
  for (int z = 0; z < 6; ++z) CHECK(static_cast<int>(rows[z].size()) == expected[z]);
  for (int z = 0; z + 1 < 6; ++z)
    for (int y : rows[z + 1]) CHECK(rows[z].count(y) == 1); // darker layers contain the lighter ones' lines
  // Seeded: the same seed, the same texture; another seed, other rows.
  CHECK(shading::makeHatchTexture(p).level(0).texels == texels);
  CHECK(shading::makeHatchTexture({256, 6, 43}).level(0).texels != texels);
  CHECK(shading::hatchLinesInLayer(4, 512) == 320);
}

TEST_CASE("Pencil: the tone darkens monotonically as n . l falls", "[shading][pencil]") {
  const raster::Texture t = shading::makeHatchTexture({128, 6, 7});
  raster::Sampler smp;
  smp.wrapS = smp.wrapT = raster::Wrap::Repeat;
  smp.wrapR = raster::Wrap::ClampToEdge;
  const shading::glsl::sampler3D hatch{&t, smp};
  // Over a whole period of the texture (every texel centre in s and t), the mean is the
  // p-interpolation of the layers' means, which nesting makes monotone.
  double previous = 2.0;
  for (int step = 0; step <= 50; ++step) {
    const float angle = static_cast<float>(step) / 50.0F * 1.5707964F; // n . l = cos(angle) from 1 to 0
    const glm::vec3 n(0, 0, 1), l(std::sin(angle), 0, std::cos(angle));
    double sum = 0;
    for (int j = 0; j < 128; ++j)
      for (int i = 0; i < 128; i += 4) {
        const glm::vec2 st((i + 0.5F) / 128, (j + 0.5F) / 128);
        const shading::glsl::Pencil v{n, l, st, st + glm::vec2(0.25F, 0.5F), st + glm::vec2(0.5F, 0.25F)};
        sum += shading::glsl::pencilFragment(v, {}, {hatch, {}}, {}).r;
      }
    const double mean = sum / (128.0 * 32.0);
    INFO("n.l = " << std::cos(angle));
    CHECK(mean <= previous + 1e-6);
    previous = mean;
  }
  CHECK(previous < 0.1); // n . l = 0: the darkest layer
}

TEST_CASE("Three-tone without lines: exactly three colours besides the background", "[shading][three-tone]") {
  for (const char* mesh : {"horse", "camel", "bunny", "fandisk"}) {
    shading::Scene s = meshScene(mesh, shading::Style::ThreeTone, {60, 20}, 320, 240);
    const raster::Framebuffer fb = shading::renderCpu(s);
    std::set<std::array<std::uint8_t, 4>> colours;
    for (const auto& c : fb.colours()) colours.insert(c);
    colours.erase({255, 255, 255, 255});
    INFO(mesh);
    CHECK(colours.size() == 3);
    // 0.6, 1.0 and 1.2 (clamped) times the default diffuse (0.85, 0.55, 0.25).
    const auto d = [](float k, float c) { return raster::toUnorm8(std::min(1.0F, k * c)); };
    for (float k : {0.6F, 1.0F, 1.2F}) CHECK(colours.count({d(k, 0.85F), d(k, 0.55F), d(k, 0.25F), 255}) == 1);
  }
}

TEST_CASE("Lines: boundary lines trace the open mesh's border, line colour only where lines are", "[shading][lines]") {
  shading::SceneOptions o;
  o.width = 320, o.height = 240;
  o.style = shading::Style::Flat;
  o.diffuse = glm::vec3(1.0F);
  o.lines.add(preprocess::LineType::Boundary);
  o.lineColour = glm::vec3(0.0F);
  o.camera.elevationDeg = 30;
  const preprocess::Mesh& m = sharedMesh("mesh_with_border");
  const shading::Scene s = shading::makeScene(m, o);
  CHECK(s.linePoints.size() == 2 * 80); // the 80 boundary edges nprt info counts
  const raster::Framebuffer fb = shading::renderCpu(s);
  std::size_t black = 0;
  for (const auto& c : fb.colours()) black += c == raster::Rgba8{0, 0, 0, 255};
  CHECK(black > 200); // a closed border line around the patch, 2 px wide
}

namespace {
/// Every vertex inside the view volume: the rasterized triangle is the primitive itself.
bool unclipped(const raster::TracedFragment& f) {
  for (int v = 0; v < f.vertexCount; ++v) {
    const glm::vec4& c = f.clip[v];
    if (!(std::abs(c.x) <= c.w && std::abs(c.y) <= c.w && std::abs(c.z) <= c.w)) return false;
  }
  return true;
}
} // namespace

TEST_CASE("Pixel trace (--debug-pixel): the replay of a pixel ends as the full render, each stage consistent",
          "[shading][trace]") {
  shading::SceneOptions o;
  o.width = 160, o.height = 120;
  o.style = shading::Style::Pencil;
  o.lines = shading::featureEdgeLines();
  o.camera.up = shading::UpAxis::Z, o.camera.azimuthDeg = 90, o.camera.elevationDeg = 10;
  const shading::Scene horse = shading::makeScene(sharedMesh("horse"), o);
  const shading::Scene soup = soupScene(5, shading::Style::Normals, 96, 72, 400);
  for (const shading::Scene* s : {&horse, &soup}) {
    const raster::Framebuffer full = shading::renderCpu(*s);
    Rng rng{17};
    for (int k = 0; k < 120; ++k) {
      raster::PixelTrace trace;
      trace.x = static_cast<int>(rng.uniform(0, s->width)), trace.y = static_cast<int>(rng.uniform(0, s->height));
      raster::Framebuffer replay(s->width, s->height, raster::DepthFormat::D24, true);
      shading::renderCpu(*s, replay, &trace);
      const std::size_t i = full.index(trace.x, trace.y);
      INFO("pixel " << trace.x << ", " << trace.y);
      CHECK(replay.colours()[i] == full.colours()[i]);
      CHECK(replay.depthStorage()[i] == full.depthStorage()[i]);
      CHECK(replay.primitiveIdStorage()[i] == full.primitiveIdStorage()[i]);
      // Coverage is the edge functions' signs; the last fragment written is the pixel's final one.
      const raster::TracedFragment* last = nullptr;
      for (const raster::TracedFragment& f : trace.fragments) {
        const bool inside = f.edge[0] >= 0 && f.edge[1] >= 0 && f.edge[2] >= 0 && f.edge[3] >= 0;
        CHECK(f.covered == inside);
        if (f.covered && !f.line && unclipped(f)) {
          // The barycentrics against double-precision areas about the pixel centre, from the window
          // positions (the barycentric planes' input; the snapped ones are only for coverage):
          // l_i = A(p, v_i+1, v_i+2) / A(v0, v1, v2).
          const double px = trace.x + 0.5, py = trace.y + 0.5;
          auto area = [](double ax, double ay, double bx, double by, double cx, double cy) {
            return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
          };
          const auto& w = f.window;
          const double whole = area(w[0].x, w[0].y, w[1].x, w[1].y, w[2].x, w[2].y);
          for (int v = 0; v < 3; ++v) {
            const int a1 = (v + 1) % 3, a2 = (v + 2) % 3;
            const double l = area(px, py, w[a1].x, w[a1].y, w[a2].x, w[a2].y) / whole;
            CHECK(f.barycentric[v] == Approx(l).margin(1e-5));
          }
        }
        if (f.kept) last = &f;
      }
      if (last) {
        CHECK(last->written == full.colours()[i]);
        CHECK(last->primitiveId == full.primitiveIdStorage()[i]);
      }
    }
  }
  // A pixel of a silhouette line: its last fragment written is the line's.
  const raster::Framebuffer full = shading::renderCpu(horse);
  std::size_t onLine = 0;
  while (onLine < full.colours().size() && full.colours()[onLine] != raster::Rgba8{0, 0, 0, 255}) ++onLine;
  REQUIRE(onLine < full.colours().size());
  raster::PixelTrace trace;
  trace.x = static_cast<int>(onLine % horse.width), trace.y = static_cast<int>(onLine / horse.width);
  raster::Framebuffer replay(horse.width, horse.height, raster::DepthFormat::D24, true);
  shading::renderCpu(horse, replay, &trace);
  CHECK(trace.draws == 2);
  REQUIRE_FALSE(trace.fragments.empty());
  const auto last =
      std::find_if(trace.fragments.rbegin(), trace.fragments.rend(), [](const auto& f) { return f.kept; });
  REQUIRE(last != trace.fragments.rend());
  CHECK(last->line);
  CHECK(replay.colours()[onLine] == raster::Rgba8{0, 0, 0, 255});
}

TEST_CASE("Hatching styles: shared positions give the image of whole per-corner vertices", "[shading][pencil]") {
  // With shared positions (the scene's cornerVertex) a corner's varyings are its mesh vertex's
  // shared part and its own, copied from its attributes (render_cpu_impl.hpp); without, the
  // style's vertex function runs on every corner whole. The same bits, on both code paths.
  for (const shading::Style style : {shading::Style::Pencil, shading::Style::PencilTam})
    for (const bool simd : {true, false}) {
      INFO(shading::styleInfo(style).name << (simd ? " SIMD" : " scalar"));
      shading::SceneOptions o;
      o.width = 257, o.height = 191;
      o.style = style;
      o.camera.azimuthDeg = 30, o.camera.elevationDeg = 15;
      shading::Scene s = shading::makeScene(sharedMesh("bunny"), o);
      REQUIRE_FALSE(s.cornerVertex.empty());
      raster::setSimdEnabled(simd);
      const raster::Framebuffer shared = shading::renderCpu(s);
      s.cornerVertex.clear();
      const raster::Framebuffer whole = shading::renderCpu(s);
      raster::setSimdEnabled(true);
      CHECK(shared.colours() == whole.colours());
      CHECK(shared.depthStorage() == whole.depthStorage());
      CHECK(shared.primitiveIdStorage() == whole.primitiveIdStorage());
    }
}

TEST_CASE("The SIMD path and the scalar path give the same bits, every style", "[shading][simd]") {
  // An identity, not a golden image: the AVX2 build runs the same float operations in the same
  // order. Where the CPU has no AVX2 both runs take the scalar path and the test holds trivially.
  // Every program: the pencil style's tonal art map (a variant) too.
  INFO("SIMD path here: " << raster::simdName());
  for (const shading::StyleInfo& style : shading::stylesAndVariants())
    for (int scene = 0; scene < 3; ++scene) {
      INFO(style.name << (style.variant() ? " (variant)" : "") << " scene " << scene);
      shading::SceneOptions o;
      o.width = 257, o.height = 191; // odd sizes: partial tiles and lane batches
      o.style = style.style;
      if (scene == 1) o.lines.add(preprocess::LineType::Silhouette).add(preprocess::LineType::Crease);
      o.camera.azimuthDeg = 40.0F * static_cast<float>(scene), o.camera.elevationDeg = 15;
      const shading::Scene s = scene == 2 ? soupScene(9, style.style, 257, 191, 2000)
                                          : shading::makeScene(sharedMesh(scene == 0 ? "bunny" : "fandisk"), o);
      raster::setSimdEnabled(true);
      const raster::Framebuffer simd = shading::renderCpu(s);
      raster::setSimdEnabled(false);
      const raster::Framebuffer scalar = shading::renderCpu(s);
      raster::setSimdEnabled(true);
      CHECK(simd.colours() == scalar.colours());
      CHECK(simd.depthStorage() == scalar.depthStorage());
      CHECK(simd.primitiveIdStorage() == scalar.primitiveIdStorage());
    }
}

TEST_CASE("Colour writes off: the depths and primitive ids of the full render, the colours as cleared",
          "[shading][simd]") {
  // glColorMask(false): a depth or primitive-id pass. The visibility buffer's pass 2 then writes
  // primitive ids alone (eight at a time in the AVX2 build); odd sizes give partial tiles, whose
  // last group of eight ends past the tile's edge.
  INFO("SIMD path here: " << raster::simdName());
  for (const shading::Style style : {shading::Style::Flat, shading::Style::ThreeTone, shading::Style::Pencil})
    for (int scene = 0; scene < 3; ++scene) {
      INFO("style " << static_cast<int>(style) << " scene " << scene);
      shading::SceneOptions o;
      o.width = 257, o.height = 191;
      o.style = style;
      o.camera.azimuthDeg = 40.0F * static_cast<float>(scene), o.camera.elevationDeg = 15;
      shading::Scene s = scene == 2 ? soupScene(9, style, 257, 191, 2000)
                                    : shading::makeScene(sharedMesh(scene == 0 ? "bunny" : "fandisk"), o);
      const raster::Framebuffer full = shading::renderCpu(s);
      s.state.colourWrite = false;
      for (const bool simd : {true, false}) {
        INFO((simd ? "SIMD" : "scalar") << " path");
        raster::setSimdEnabled(simd);
        const raster::Framebuffer off = shading::renderCpu(s);
        raster::setSimdEnabled(true);
        CHECK(off.depthStorage() == full.depthStorage());
        CHECK(off.primitiveIdStorage() == full.primitiveIdStorage());
        // The background's colour, where the full render drew nothing, everywhere.
        const auto& ids = full.primitiveIdStorage();
        const auto background = std::find(ids.begin(), ids.end(), raster::kNoPrimitive) - ids.begin();
        REQUIRE(background < static_cast<std::ptrdiff_t>(ids.size()));
        const raster::Rgba8 clear = full.colours()[static_cast<std::size_t>(background)];
        CHECK(std::all_of(off.colours().begin(), off.colours().end(),
                          [&](const raster::Rgba8& c) { return std::memcmp(&c, &clear, sizeof c) == 0; }));
        std::size_t drawn = 0;
        for (const std::uint32_t id : off.primitiveIdStorage()) drawn += id != raster::kNoPrimitive;
        CHECK(drawn > 1000); // a render, not an empty frame
      }
    }
}

TEST_CASE("Clean tiles: frames into one framebuffer give the images of fresh ones, whatever came before",
          "[shading][raster]") {
  // A clear skips the tiles known to hold its values already (draw.hpp): those nothing has drawn
  // into since the last clear to the same values. Every way such a tile can change must be seen:
  // a draw into it (another view's tiles), another clear value, clear(), the mutable accessors.
  INFO("SIMD path here: " << raster::simdName());
  shading::SceneOptions o;
  o.width = 257, o.height = 191;
  o.style = shading::Style::ThreeTone;
  shading::Scene a = shading::makeScene(sharedMesh("bunny"), o);
  o.camera.azimuthDeg = 120, o.camera.elevationDeg = 40, o.camera.distance = 5.0F; // smaller, elsewhere
  shading::Scene b = shading::makeScene(sharedMesh("fandisk"), o);
  auto same = [](const raster::Framebuffer& x, const raster::Framebuffer& y) {
    return x.colours() == y.colours() && x.depthStorage() == y.depthStorage() &&
           x.primitiveIdStorage() == y.primitiveIdStorage();
  };
  const raster::Framebuffer freshA = shading::renderCpu(a), freshB = shading::renderCpu(b);
  REQUIRE(!same(freshA, freshB));
  raster::Framebuffer fb(o.width, o.height, raster::DepthFormat::D24, true);
  for (const bool simd : {true, false}) {
    INFO((simd ? "SIMD" : "scalar") << " path");
    raster::setSimdEnabled(simd);
    // Each view's empty tiles include some the other draws into, both ways round.
    for (int i = 0; i < 2; ++i) {
      shading::renderCpu(a, fb);
      CHECK(same(fb, freshA));
      shading::renderCpu(b, fb);
      CHECK(same(fb, freshB));
    }
    // Pixels of an empty tile (the bottom left corner, as both views leave it) changed behind the
    // pipeline's back, through each mutable accessor, or by clear().
    REQUIRE(freshB.primitiveId(0, 0) == raster::kNoPrimitive);
    fb.colours()[0] = {1, 2, 3, 4};
    shading::renderCpu(b, fb);
    CHECK(same(fb, freshB));
    fb.depthStorage()[1] = 7;
    shading::renderCpu(b, fb);
    CHECK(same(fb, freshB));
    fb.primitiveIdStorage()[2] = 9;
    shading::renderCpu(b, fb);
    CHECK(same(fb, freshB));
    fb.clear({9, 9, 9, 9}, 0.5F);
    shading::renderCpu(b, fb);
    CHECK(same(fb, freshB));
    // Another background: every empty tile written again.
    shading::Scene c = b;
    c.background = glm::vec4(0.25F, 0.5F, 0.75F, 1.0F);
    const raster::Framebuffer freshC = shading::renderCpu(c);
    REQUIRE(freshC.colour(0, 0) != freshB.colour(0, 0));
    shading::renderCpu(c, fb);
    CHECK(same(fb, freshC));
    shading::renderCpu(b, fb);
    CHECK(same(fb, freshB));
  }
  raster::setSimdEnabled(true);
}

TEST_CASE("Curvature style: a sphere's curvatures in the mesh's units, over the range", "[shading]") {
  // Radius 3, off centre: the scene normalises it to the unit sphere, the values are taken back.
  // Rusinkiewicz with Max's normals on this icosphere is within 3e-5 of exact (measured); 1e-3 is
  // that with a margin, far below what a wrong unit would give (3x, 9x).
  const preprocess::Icosphere ico = preprocess::icosphere(4);
  preprocess::Mesh mesh;
  for (const glm::dvec3& p : ico.positions) mesh.positions.push_back(glm::vec3(3.0 * p + glm::dvec3(5, -2, 1)));
  mesh.triangles = ico.triangles;
  shading::SceneOptions o;
  o.style = shading::Style::Curvature;
  o.estimator = "rusinkiewicz2004";
  o.estimatorOptions = {preprocess::NormalWeighting::Max1999};
  struct Case {
    shading::CurvatureQuantity q;
    double value; // on a sphere of radius r: k1 = k2 = H = 1/r, K = 1/r^2
  };
  for (const Case c :
       {Case{shading::CurvatureQuantity::K1, 1.0 / 3}, Case{shading::CurvatureQuantity::K2, 1.0 / 3},
        Case{shading::CurvatureQuantity::Mean, 1.0 / 3}, Case{shading::CurvatureQuantity::Gaussian, 1.0 / 9}}) {
    INFO(shading::curvatureQuantityName(c.q));
    o.curvature = c.q;
    o.curvatureRange = 0; // automatic: the 95th percentile of |value|, here the value itself
    const shading::Scene s = shading::makeScene(mesh, o);
    CHECK(s.curvatureRange == Approx(c.value).epsilon(1e-3));
    REQUIRE(s.curvature.size() == mesh.positions.size());
    for (float x : s.curvature) CHECK(x == Approx(1.0).epsilon(1e-3));
    o.curvatureRange = static_cast<float>(4 * c.value); // given: the values are a quarter of it
    const shading::Scene quarter = shading::makeScene(mesh, o);
    CHECK(quarter.curvatureRange == static_cast<float>(4 * c.value));
    for (float x : quarter.curvature) CHECK(x == Approx(0.25).epsilon(1e-3));
  }
  CHECK(shading::makeScene(mesh, o).background == glm::vec4(1.0F)); // white behind the colours
}

TEST_CASE("Curvature style: Moreland's cool-to-warm map at its entries, clamped outside [-1, 1]", "[shading]") {
  const glm::vec3 blue = glm::vec3(59, 76, 192) / 255.0F, grey = glm::vec3(221) / 255.0F,
                  red = glm::vec3(180, 4, 38) / 255.0F;
  auto near = [](glm::vec3 a, glm::vec3 b) { return glm::all(glm::lessThan(glm::abs(a - b), glm::vec3(1e-6F))); };
  CHECK(near(shading::divergingColour(-1.0F), blue));
  CHECK(near(shading::divergingColour(-7.0F), blue));
  CHECK(near(shading::divergingColour(0.0F), grey));
  CHECK(near(shading::divergingColour(1.0F), red));
  CHECK(near(shading::divergingColour(3.0F), red));
  CHECK(near(shading::divergingColour(0.5F), glm::vec3(244, 154, 123) / 255.0F));
  CHECK(near(shading::divergingColour(-0.25F), glm::vec3(184, 208, 249) / 255.0F));
  // Linear between entries: halfway from grey to the next.
  CHECK(near(shading::divergingColour(0.125F), 0.5F * (grey + glm::vec3(245, 196, 173) / 255.0F)));
  // Diverging: blue dominates below 0, red above, and the two halves get darker away from 0.
  for (float x = 0.05F; x <= 1.0F; x += 0.05F) {
    const glm::vec3 up = shading::divergingColour(x), down = shading::divergingColour(-x);
    CHECK(up.r > up.b);
    CHECK(down.b > down.r);
  }
}

TEST_CASE("Orientation: signed up axes name their frames, rotations apply about x, then y, then z", "[shading]") {
  using shading::UpAxis;
  for (UpAxis up : {UpAxis::X, UpAxis::Y, UpAxis::Z, UpAxis::NegX, UpAxis::NegY, UpAxis::NegZ}) {
    INFO(shading::upAxisName(up));
    CHECK(shading::parseUpAxis(shading::upAxisName(up)) == up);
    const shading::Frame f = shading::frameOf(up);
    CHECK(glm::dot(f.up, f.front) == 0.0F);
    CHECK(glm::dot(f.up, f.right) == 0.0F);
    CHECK(glm::dot(f.front, f.right) == 0.0F);
  }
  CHECK(shading::parseUpAxis("+z") == UpAxis::Z);
  CHECK_FALSE(shading::parseUpAxis("-w"));
  CHECK_FALSE(shading::parseUpAxis("--y"));
  CHECK_FALSE(shading::parseUpAxis(""));
  // A negative axis: its positive one's frame turned half a turn about front.
  for (auto [pos, neg] : {std::pair{UpAxis::X, UpAxis::NegX}, {UpAxis::Y, UpAxis::NegY}, {UpAxis::Z, UpAxis::NegZ}}) {
    const shading::Frame p = shading::frameOf(pos), n = shading::frameOf(neg);
    CHECK(n.up == -p.up);
    CHECK(n.front == p.front);
    CHECK(n.right == -p.right);
  }
  // 90 degrees about x takes y to z; about y, z to x; about z, x to y. In order, (90, 90, 0) takes
  // y to z (about x first) and then z to x (about y): x. The other order would leave y at z.
  auto near = [](glm::vec3 a, glm::vec3 b) { return glm::length(a - b) < 1e-6F; };
  CHECK(near(shading::modelRotation({90, 0, 0}) * glm::vec3(0, 1, 0), {0, 0, 1}));
  CHECK(near(shading::modelRotation({0, 90, 0}) * glm::vec3(0, 0, 1), {1, 0, 0}));
  CHECK(near(shading::modelRotation({0, 0, 90}) * glm::vec3(1, 0, 0), {0, 1, 0}));
  CHECK(near(shading::modelRotation({90, 90, 0}) * glm::vec3(0, 1, 0), {1, 0, 0}));
  CHECK(near(shading::modelRotation({0, 90, 90}) * glm::vec3(0, 0, 1), {0, 1, 0}));
}

TEST_CASE("Orthographic camera: the image does not depend on the distance, depth is the eye plane's distance",
          "[shading]") {
  shading::SceneOptions o;
  o.width = 200, o.height = 150, o.style = shading::Style::Normals;
  o.camera.azimuthDeg = 40, o.camera.elevationDeg = 20;
  o.camera.projection = shading::Projection::Orthographic;
  const preprocess::Mesh& mesh = sharedMesh("fandisk");
  o.camera.distance = 3;
  const shading::Scene near = shading::makeScene(mesh, o);
  o.camera.distance = 6;
  const shading::Scene far = shading::makeScene(mesh, o);
  const raster::Framebuffer a = shading::renderCpu(near), b = shading::renderCpu(far);
  // Moving the eye along the view direction moves nothing across the image: eye-space x and y
  // are the same up to the last bit of lookAt's normalised direction, so the same triangles win
  // but where a pixel centre lies within that rounding of an edge.
  std::size_t covered = 0, differ = 0;
  double worst = 0;
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x) {
      if (a.primitiveId(x, y) != b.primitiveId(x, y)) ++differ;
      if (a.primitiveId(x, y) == raster::kNoPrimitive || a.primitiveId(x, y) != b.primitiveId(x, y)) continue;
      ++covered;
      // Window depth is linear in the distance d from the eye's plane: d = near + z (far - near).
      const double da = near.camera.near + a.depth(x, y) * (near.camera.far - near.camera.near);
      const double db = far.camera.near + b.depth(x, y) * (far.camera.far - far.camera.near);
      worst = std::max(worst, std::abs(db - da - 3.0));
    }
  CHECK(differ * 1000 <= covered);
  CHECK(covered > 3000);
  // D24 steps of (far - near) / 2^24 = 1.3e-7 and float rounding of the projection: 1e-5.
  CHECK(worst < 1e-5);
  // The perspective camera at the same distances draws the fandisk at two sizes.
  o.camera.projection = shading::Projection::Perspective;
  std::size_t coveredNear = 0, coveredFar = 0;
  {
    o.camera.distance = 3;
    const raster::Framebuffer pn = shading::renderCpu(shading::makeScene(mesh, o));
    o.camera.distance = 6;
    const raster::Framebuffer pf = shading::renderCpu(shading::makeScene(mesh, o));
    for (int y = 0; y < o.height; ++y)
      for (int x = 0; x < o.width; ++x)
        coveredNear += pn.primitiveId(x, y) != raster::kNoPrimitive,
            coveredFar += pf.primitiveId(x, y) != raster::kNoPrimitive;
  }
  CHECK(coveredNear > 3 * coveredFar);
}

TEST_CASE("Supersample: the samples are the larger render's, resolved in linear light", "[shading][supersample]") {
  // The resolve's arithmetic: sRGB decode and encode are inverse on every byte; a block of one
  // colour resolves to it; black and white half and half to the encoding of 0.5 (188, not 128);
  // transparent samples add no colour, only alpha; the depth is the nearest sample's.
  raster::Framebuffer fb(4, 2);
  for (int k = 0; k < 256; ++k) {
    const auto v = static_cast<std::uint8_t>(k);
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x) fb.colour(x, y) = {v, v, v, 255};
    fb.colour(2, 0) = fb.colour(3, 1) = {0, 0, 0, 255};
    fb.colour(3, 0) = fb.colour(2, 1) = {255, 255, 255, 255};
    const raster::Framebuffer r = shading::resolveSupersample(fb, 2);
    REQUIRE(r.width() == 2);
    CHECK(r.colour(0, 0) == raster::Rgba8{v, v, v, 255});
    CHECK(r.colour(1, 0) == raster::Rgba8{188, 188, 188, 255});
  }
  fb.colour(0, 0) = fb.colour(1, 1) = {200, 40, 10, 255};
  fb.colour(1, 0) = fb.colour(0, 1) = {0, 0, 0, 0};
  fb.depthStorage() = {900, 500, 7, 8, 700, 600, 9, 10};
  const raster::Framebuffer r = shading::resolveSupersample(fb, 2);
  CHECK(r.colour(0, 0) == raster::Rgba8{200, 40, 10, 128});
  CHECK(r.depthBits(0, 0) == 500);
  CHECK(r.depthBits(1, 0) == 7);
  CHECK_THROWS(shading::resolveSupersample(raster::Framebuffer(3, 2), 2));

  // A scene of N x N samples is the scene N times as large, lines N times as wide, the map's
  // level of detail the final image's: without lines, the same bits as that render.
  shading::SceneOptions o;
  o.width = 90, o.height = 60, o.style = shading::Style::ThreeTone;
  o.camera.azimuthDeg = 40, o.camera.elevationDeg = 15;
  shading::SceneOptions big = o;
  big.width = 270, big.height = 180;
  o.supersample = 3;
  const preprocess::Mesh& camel = sharedMesh("camel");
  const shading::Scene s = shading::makeScene(camel, o);
  CHECK(std::pair{s.width, s.height} == std::pair{270, 180});
  const raster::Framebuffer samples = shading::renderCpu(s), plain = shading::renderCpu(shading::makeScene(camel, big));
  CHECK(samples.colours() == plain.colours());
  CHECK(samples.depthStorage() == plain.depthStorage());
  o.lines = big.lines = shading::featureEdgeLines();
  CHECK(shading::makeScene(camel, o).lineState.lineWidth == 3 * shading::makeScene(camel, big).lineState.lineWidth);
  o.style = big.style = shading::Style::Pencil;
  CHECK(shading::makeScene(camel, o).tamScale() == 3.0F * 256.0F);
  CHECK(shading::makeScene(camel, big).tamScale() == 256.0F);
  // Limits: 1 .. 4, at most 8192 samples across, lines at most 255 samples wide.
  for (const auto& [n, width, line] : {std::tuple{5, 90, 2.0F}, {0, 90, 2.0F}, {4, 2049, 2.0F}, {4, 90, 64.0F}}) {
    INFO(n << " " << width << " " << line);
    shading::SceneOptions bad = o;
    bad.supersample = n, bad.width = width, bad.lineWidth = line;
    CHECK_THROWS_AS(shading::makeScene(camel, bad), UsageError);
  }
}

TEST_CASE("Multisampling: a pixel whose four samples show the single-sampled primitive has its colour",
          "[shading][msaa]") {
  // The fragment is shaded once, at the pixel's centre (GL 4.6 §14.3.1): where every sample shows
  // the primitive that owns the centre without multisampling, the resolve of four equal colours is
  // that colour, bit for bit; and no pixel differs elsewhere unless its samples differ.
  for (const shading::Style style : {shading::Style::ThreeTone, shading::Style::Pencil, shading::Style::Normals}) {
    INFO(shading::styleName(style));
    shading::Scene one = meshScene("horse", style, {90.0F, 10.0F}, 160, 120);
    shading::Scene four = one;
    four.samples = 4;
    const raster::Framebuffer a = shading::renderCpu(one);
    const std::vector<raster::Framebuffer> s = shading::renderCpuSamples(four);
    const raster::Framebuffer r = shading::resolveMultisample(s);
    std::size_t interior = 0, edge = 0, differ = 0;
    for (int y = 0; y < 120; ++y)
      for (int x = 0; x < 160; ++x) {
        const std::uint32_t id = a.primitiveId(x, y);
        bool same = true, alike = true;
        for (const raster::Framebuffer& f : s) {
          same = same && f.primitiveId(x, y) == id;
          alike = alike && f.primitiveId(x, y) == s[0].primitiveId(x, y);
        }
        if (same) {
          ++interior;
          differ += r.colour(x, y) != a.colour(x, y);
        } else if (!alike) {
          ++edge;
        }
      }
    CHECK(differ == 0);
    CHECK(interior > 10000);
    CHECK(edge > 100);
  }
}

TEST_CASE("Multisampling over a transparent background: straight alpha, the covered samples' colour",
          "[shading][msaa]") {
  std::vector<raster::Framebuffer> s;
  for (int k = 0; k < 4; ++k) {
    s.emplace_back(1, 1);
    s.back().colour(0, 0) = k < 2 ? raster::Rgba8{200, 100, 51, 255} : raster::Rgba8{0, 0, 0, 0};
  }
  raster::Framebuffer r = shading::resolveMultisample(s);
  CHECK(r.colour(0, 0)[3] == 128); // 510 / 4 = 127.5, llvmpipe's float rounding gives 128
  CHECK(r.colour(0, 0)[0] == 100); // premultiplied: half the colour
  shading::straightenAlpha(r, 4, glm::vec4(0.0F));
  for (int k = 0; k < 3; ++k) CHECK(std::abs(int(r.colour(0, 0)[k]) - int(s[0].colour(0, 0)[k])) <= 1);
  CHECK(r.colour(0, 0)[3] == 128);
  // Not over an opaque background, nor with one sample.
  raster::Framebuffer same = shading::resolveMultisample(s);
  shading::straightenAlpha(same, 4, glm::vec4(1.0F));
  CHECK(same.colours() == shading::resolveMultisample(s).colours());
  shading::straightenAlpha(same, 1, glm::vec4(0.0F));
  CHECK(same.colours() == shading::resolveMultisample(s).colours());
}
