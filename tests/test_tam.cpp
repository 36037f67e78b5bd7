// The pencil style's tonal art map hatching (issue 12): the map's nesting and tones, its texture,
// seed independence, smoothed directions, the derivatives both fragment paths give, and the
// distance-scaled line width.

#include "nprt/core/random.hpp"
#include "nprt/preprocess/direction_field.hpp"
#include "nprt/preprocess/icosphere.hpp"
#include "nprt/raster/sample_linear_array.hpp"
#include "nprt/raster/trace.hpp"
#include "nprt/shading/scene.hpp"
#include "nprt/shading/tonal_art_map.hpp"
#include "scene_support.hpp"

#include "../shading/src/style_math.hpp" // the styles' GLSL compiled as C++

#include <catch2/catch.hpp>
#include <glm/glm.hpp>

#include <cmath>
#include <cstring>

using namespace nprt;

namespace {
struct DirectionMesh {
  std::vector<glm::vec3> positions;
  std::vector<preprocess::Triangle> triangles;
  preprocess::Curvature curvature;
};

/// A cylinder of radius r and height h, T1 around it (k1 = 1 / r), T2 along it (k2 = 0): exact.
DirectionMesh cylinderWithDirections(float r, float h, int around, int along) {
  DirectionMesh m;
  for (int j = 0; j <= along; ++j)
    for (int i = 0; i < around; ++i) {
      const float a = 2.0F * 3.14159265F * static_cast<float>(i) / static_cast<float>(around);
      m.positions.push_back({r * std::cos(a), r * std::sin(a), h * static_cast<float>(j) / static_cast<float>(along)});
      const glm::vec3 n(std::cos(a), std::sin(a), 0), t1(-std::sin(a), std::cos(a), 0);
      m.curvature.normal.push_back(n);
      m.curvature.t1.push_back(t1);
      m.curvature.t2.push_back(glm::cross(n, t1));
      m.curvature.k1.push_back(1.0F / r);
      m.curvature.k2.push_back(0.0F);
      m.curvature.valid.push_back(1);
    }
  for (int j = 0; j < along; ++j)
    for (int i = 0; i < around; ++i) {
      const auto v = [&](int a, int b) { return static_cast<preprocess::Index>(b * around + (a % around)); };
      m.triangles.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      m.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  return m;
}

/// The unit icosphere, k1 = k2 = 1 (umbilic everywhere), T1 at a random angle per vertex.
DirectionMesh sphereWithRandomDirections(int levels, std::uint64_t seed) {
  const preprocess::Icosphere ico = preprocess::icosphere(levels);
  DirectionMesh m;
  m.triangles = ico.triangles;
  SplitMix64 random{seed};
  for (const glm::dvec3& p : ico.positions) {
    const glm::vec3 n = glm::normalize(glm::vec3(p));
    const glm::vec3 u = glm::normalize(glm::cross(n, std::abs(n.x) < 0.9F ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0)));
    const glm::vec3 w = glm::cross(n, u);
    const float a = static_cast<float>(random.uniform(0, 3.14159265));
    const glm::vec3 t1 = std::cos(a) * u + std::sin(a) * w;
    m.positions.push_back(n);
    m.curvature.normal.push_back(n);
    m.curvature.t1.push_back(t1);
    m.curvature.t2.push_back(glm::cross(n, t1));
    m.curvature.k1.push_back(1.0F);
    m.curvature.k2.push_back(1.0F);
    m.curvature.valid.push_back(1);
  }
  return m;
}

/// The mean angle between the lines T1 of an edge's two ends, the far one projected into the
/// near one's tangent plane (a line field: T1 and -T1 are the same), in degrees.
double meanNeighbourAngleDeg(const DirectionMesh& m) {
  double sum = 0;
  std::size_t n = 0;
  for (const preprocess::Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      const preprocess::Index a = t[k], b = t[(k + 1) % 3];
      const glm::vec3 na = m.curvature.normal[a];
      const glm::vec3 p = glm::normalize(m.curvature.t1[b] - glm::dot(m.curvature.t1[b], na) * na);
      sum += glm::degrees(std::acos(std::min(1.0F, std::abs(glm::dot(p, m.curvature.t1[a]))))), ++n;
    }
  return sum / static_cast<double>(n);
}

const shading::TonalArtMap& defaultMap() {
  static const shading::TonalArtMap m = shading::makeTonalArtMap({});
  return m;
}
} // namespace

TEST_CASE("Tonal art map: tones nest, levels nest, every tone near its target", "[shading][tam]") {
  const shading::TonalArtMap& m = defaultMap();
  const int levels = m.params.drawnLevels;
  REQUIRE(m.images.size() == static_cast<std::size_t>(shading::kTamTones + 1));
  // A darker tone holds every stroke of the lighter one: no texel gets lighter from tone to tone.
  for (int t = 1; t <= shading::kTamTones; ++t)
    for (int l = 0; l < levels; ++l) {
      const auto& lighter = m.images[t - 1][l];
      const auto& darker = m.images[t][l];
      std::size_t lighterTexels = 0;
      for (std::size_t i = 0; i < darker.size(); ++i) lighterTexels += darker[i] > lighter[i] ? 1 : 0;
      INFO("tone " << t << " level " << l);
      CHECK(lighterTexels == 0);
    }
  // A stroke chosen at a coarse level is in every finer level of its tone: ink under its middle.
  std::size_t checked = 0;
  for (const shading::TamStroke& s : m.strokes)
    for (int l = 0; l <= s.level; ++l) {
      const int n = m.levelSize(l);
      const float along = s.alongT ? s.cy : s.cx, across = (s.alongT ? s.cx : s.cy) + s.bend;
      const int a = static_cast<int>(std::floor(along * n)) & (n - 1);
      const int b = static_cast<int>(std::floor(across * n)) & (n - 1);
      const int x = s.alongT ? b : a, y = s.alongT ? a : b;
      CHECK(m.images[s.tone][l][static_cast<std::size_t>(y) * n + x] < 1.0F);
      ++checked;
    }
  CHECK(checked > m.strokes.size()); // coarse strokes were checked at several levels
  // Single hatching for tones 1-3, strokes along t (cross-hatching) from tone 4 on.
  for (const shading::TamStroke& s : m.strokes) CHECK(s.alongT == (s.tone > 3));
  // Each level's mean within half a stroke's darkening of the target (a level stops at whichever
  // stroke count is nearer): a stroke is at most 0.65 size_l long and 2.4 texels wide, at most
  // the grade's blackest dark, over size_l^2 texels.
  const double blackest = shading::Graphite::ofGrade(m.params.grade).blackest;
  for (int t = 0; t <= shading::kTamTones; ++t)
    for (int l = 0; l < levels; ++l) {
      const double n = m.levelSize(l);
      INFO("tone " << t << " level " << l << " mean " << m.mean(t, l) << " target " << m.target(t));
      CHECK(std::abs(m.mean(t, l) - m.target(t)) <= 0.5 * 0.65 * n * 2.4 * blackest / (n * n));
    }
}

TEST_CASE("Tonal art map: toroidal, seeded, and its tones do not depend on the seed", "[shading][tam]") {
  const shading::TonalArtMap& m = defaultMap();
  // Toroidal: the jump from the last column to the first is no larger than between neighbours.
  const auto& im = m.images[3][0];
  const int n = m.levelSize(0);
  double seam = 0, inside = 0;
  for (int y = 0; y < n; ++y) {
    seam += std::abs(im[y * n + n - 1] - im[y * n]);
    for (int x = 1; x < n; ++x) inside += std::abs(im[y * n + x] - im[y * n + x - 1]);
  }
  CHECK(seam / n <= 1.2 * inside / (n * (n - 1.0)));
  // The same seed, the same map; another seed, other strokes but the same tones.
  shading::TamParams p;
  CHECK(shading::makeTonalArtMap(p).images == m.images);
  p.seed = 2;
  const shading::TonalArtMap other = shading::makeTonalArtMap(p);
  CHECK(other.images != m.images);
  for (int t = 1; t <= shading::kTamTones; ++t) CHECK(std::abs(other.mean(t, 0) - m.mean(t, 0)) <= 0.01);
  // Bad parameters are refused, not drawn.
  p.size = 100;
  CHECK_THROWS_WITH(shading::makeTonalArtMap(p), Catch::Contains("power of two"));
}

TEST_CASE("Tonal art map texture: two tones and the darker one's thresholds a layer, a full mip chain",
          "[shading][tam]") {
  const shading::TonalArtMap& m = defaultMap();
  const raster::Texture t = m.texture();
  CHECK(t.target() == raster::TextureTarget::Tex2DArray);
  CHECK(t.levelCount() == 9); // 256 .. 1
  CHECK(t.level(8).width == 1);
  REQUIRE(m.thresholds.size() == static_cast<std::size_t>(shading::kTamTones));
  for (int l = 0; l < t.levelCount(); ++l) {
    const raster::TextureLevel& v = t.level(l);
    REQUIRE(v.depth == shading::kTamTones);
    const std::size_t texels = static_cast<std::size_t>(v.width) * v.height;
    for (int k = 1; k <= shading::kTamTones; ++k)
      for (std::size_t i = 0; i < texels; i += 97) {
        const std::uint8_t* c = &v.texels[((k - 1) * texels + i) * 4];
        INFO("level " << l << ", tone " << k << ", texel " << i);
        if (l < m.params.drawnLevels) { // the drawn levels: the two tones, the thresholds, A = 1
          CHECK(c[0] == std::lround(m.images[k - 1][l][i] * 255.0F));
          CHECK(c[1] == std::lround(m.images[k][l][i] * 255.0F));
          CHECK(c[2] == std::lround(m.thresholds[k - 1][l][i] * 255.0F));
          CHECK(c[3] == 255);
        } else { // box-filtered: linear between the tones
          CHECK(c[2] == 128);
          CHECK(c[3] == 0);
        }
        CHECK(c[1] <= c[0] + 1); // the darker tone holds every stroke of the lighter (rounded box filters)
      }
  }
}

TEST_CASE("Threshold textures: every texel goes from the lighter tone to the darker, the mean tone evenly",
          "[shading][tam]") {
  // styles.glsl tamTexel, the CPU backend's own: at f = 0 the lighter tone and at f = 1 the darker,
  // exactly (so the layers meet without a step at whole tones), monotone between; and since each
  // texel's threshold is its stroke's middle in the tone's darkening, the mean over a level rises
  // with f as evenly as the strokes allow: the ramps (a quarter of a tone, its thresholds mapped
  // into [1/8, 7/8]) bend a continuum of strokes off the line by at most
  // w (1 - 2 w) / (2 (1 - w)) = 1/12 of the tone's step, and the strokes come whole, each up to
  // half its share off (at the coarsest drawn level, 32 texels, a stroke is some 0.2 of a step):
  // within 0.2 of a step in all.
  const shading::TonalArtMap& m = defaultMap();
  const raster::Texture t = m.texture();
  for (int l = 0; l < m.params.drawnLevels; ++l) {
    const raster::TextureLevel& v = t.level(l);
    const std::size_t texels = static_cast<std::size_t>(v.width) * v.height;
    for (int k = 1; k <= shading::kTamTones; ++k) {
      const std::uint8_t* texel = &v.texels[(k - 1) * texels * 4];
      auto at = [&](std::size_t i, float f) {
        const glm::vec4 c(texel[4 * i] / 255.0F, texel[4 * i + 1] / 255.0F, texel[4 * i + 2] / 255.0F,
                          texel[4 * i + 3] / 255.0F);
        return shading::glsl::tamTexel(c, f);
      };
      double lighter = 0, darker = 0;
      for (std::size_t i = 0; i < texels; ++i) {
        REQUIRE(at(i, 0.0F) == texel[4 * i] / 255.0F);
        REQUIRE(at(i, 1.0F) == texel[4 * i + 1] / 255.0F);
        lighter += at(i, 0.0F), darker += at(i, 1.0F);
        for (float f = 0.05F; f < 1.0F; f += 0.05F) REQUIRE(at(i, f) <= at(i, f - 0.05F) + 1e-6F);
      }
      for (float f = 0.1F; f < 1.0F; f += 0.1F) {
        double mean = 0;
        for (std::size_t i = 0; i < texels; ++i) mean += at(i, f);
        const double deviation = std::abs(mean - (lighter + f * (darker - lighter))) / (lighter - darker);
        INFO("level " << l << ", tone " << k << ", f " << f);
        CHECK(deviation <= 0.2);
      }
    }
  }
}

TEST_CASE("The 2D-array sampler gives textureLod's bits at any level of detail", "[shading][tam]") {
  const raster::Texture t = defaultMap().texture();
  raster::Sampler smp;
  smp.minFilter = raster::Filter::LinearMipmapLinear;
  smp.magFilter = raster::Filter::Linear;
  const auto fast = raster::LinearSamplerArray::of(t, smp);
  REQUIRE(fast);
  SplitMix64 rng{3};
  for (int k = 0; k < 20000; ++k) {
    const glm::vec3 str(static_cast<float>(rng.uniform(-40, 40)), static_cast<float>(rng.uniform(-3, 3)),
                        static_cast<float>(rng.uniform(-0.7, 1.7)));
    float lod = static_cast<float>(rng.uniform(-2, 11));
    if (k % 3 == 0) lod = std::floor(lod); // the TAM shader's whole levels
    const glm::vec4 a = fast->sampleLod(str, lod), b = raster::textureLod(t, smp, str, lod);
    INFO(str.x << ' ' << str.y << ' ' << str.z << " lod " << lod);
    CHECK(std::memcmp(&a, &b, sizeof a) == 0);
  }
  // A sampler it does not specialise: CLAMP_TO_EDGE.
  smp.wrapS = raster::Wrap::ClampToEdge;
  CHECK_FALSE(raster::LinearSamplerArray::of(t, smp));
}

TEST_CASE("TAM hatching: the tone does not depend on the seed", "[shading][tam]") {
  // The horse at four times the default distance: the mean intensity of its pixels for two seeds
  // (other strokes, other offsets) within 0.02 (issue 12's bound).
  const preprocess::Mesh& horse = test::sharedMesh("horse");
  auto meanTone = [&](std::uint64_t seed) {
    shading::SceneOptions o;
    o.width = 400, o.height = 300;
    o.style = shading::Style::Pencil;
    o.camera.up = shading::UpAxis::Z;
    o.camera.azimuthDeg = 90, o.camera.elevationDeg = 10;
    o.camera.distance = 4 * 3.66F;
    o.lightAzimuthDeg = 70, o.lightElevationDeg = 20;
    o.seed = seed;
    const raster::Framebuffer fb = shading::renderCpu(shading::makeScene(horse, o));
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < fb.colours().size(); ++i)
      if (fb.primitiveIdStorage()[i] != raster::kNoPrimitive) sum += fb.colours()[i][0] / 255.0, ++n;
    REQUIRE(n > 500);
    return sum / static_cast<double>(n);
  };
  const double a = meanTone(1), b = meanTone(2);
  INFO("seed 1: " << a << ", seed 2: " << b);
  CHECK(std::abs(a - b) <= 0.02);
}

TEST_CASE("TAM hatching: the visibility buffer's derivatives are the quad path's", "[shading][tam]") {
  // The pixel trace replays a pixel through the per-quad path (helper lanes, dFdx within the
  // quad); the full render shades through the visibility buffer, whose derivatives come from the
  // primitive at the pixel's quad neighbours. Both must give the pixel the same colour, at pixels
  // of each parity in x and y.
  shading::SceneOptions o;
  o.width = 320, o.height = 240;
  o.style = shading::Style::Pencil;
  o.camera.azimuthDeg = 30, o.camera.elevationDeg = 10;
  const shading::Scene s = shading::makeScene(test::sharedMesh("bunny"), o);
  REQUIRE(s.style == shading::Style::PencilTam);
  const raster::Framebuffer full = shading::renderCpu(s);
  int traced = 0;
  for (int y = 100; y < 104; ++y)
    for (int x = 150; x < 170; x += 3) {
      raster::PixelTrace trace;
      trace.x = x, trace.y = y;
      raster::Framebuffer replay(s.width, s.height, raster::DepthFormat::D24, true);
      shading::renderCpu(s, replay, &trace);
      if (full.primitiveIdStorage()[full.index(x, y)] == raster::kNoPrimitive) continue;
      INFO("pixel " << x << ", " << y);
      CHECK(replay.colours()[replay.index(x, y)] == full.colours()[full.index(x, y)]);
      ++traced;
    }
  CHECK(traced >= 20);
}

TEST_CASE("Smoothed directions: kept where anisotropic, combed where umbilic", "[shading][tam]") {
  // A cylinder (k1 = 1/r around it, k2 = 0): its exact directions stay within 1 degree.
  const DirectionMesh cyl = cylinderWithDirections(1.0F, 2.0F, 48, 12);
  preprocess::Curvature c = cyl.curvature;
  preprocess::smoothPrincipalDirections(cyl.positions, cyl.triangles, c);
  for (std::size_t v = 0; v < c.t1.size(); ++v)
    CHECK(std::abs(glm::dot(c.t1[v], cyl.curvature.t1[v])) >= std::cos(glm::radians(1.0F)));
  // A sphere (umbilic: k1 = k2, no direction of its own): random directions become a smooth
  // field, the mean angle between neighbours falls from about 45 degrees to under 10.
  DirectionMesh sph = sphereWithRandomDirections(3, 11);
  const double before = meanNeighbourAngleDeg(sph);
  preprocess::smoothPrincipalDirections(sph.positions, sph.triangles, sph.curvature, 60);
  const double after = meanNeighbourAngleDeg(sph);
  INFO("before " << before << " after " << after);
  CHECK(before > 35);
  CHECK(after < 10);
}

TEST_CASE("Line width scaled by distance: at most the width, at least 1 pixel, updated with the eye", "[shading]") {
  shading::Camera cam;
  cam.eye = {0, 0, 3.66F};
  CHECK(shading::lineWidthAt(2, 0, cam) == 2.0F); // no scaling asked for
  CHECK(shading::lineWidthAt(2, 3.66F, cam) == 2.0F);
  cam.eye = {0, 7.32F, 0};
  CHECK(shading::lineWidthAt(2, 3.66F, cam) == Approx(1.0F));
  cam.eye = {0, 0, 14.64F};
  CHECK(shading::lineWidthAt(2, 3.66F, cam) == 1.0F); // 0.5 clamped to one pixel
  cam.eye = {1.2F, 0, 0};
  CHECK(shading::lineWidthAt(2, 3.66F, cam) == 2.0F); // closer than the scale: never wider than asked
  // A scene's lines (and the mesh's polygon offset) follow its camera.
  shading::SceneOptions o;
  o.style = shading::Style::ThreeTone;
  o.lines = shading::featureEdgeLines();
  o.lineWidth = 4, o.lineWidthScale = 3.66F;
  o.camera.distance = 3.66F;
  shading::Scene s = shading::makeScene(test::sharedMesh("camel"), o);
  CHECK(s.lineState.lineWidth == 4.0F);
  CHECK(s.state.offsetFactor == 6.0F);
  shading::Camera far = s.camera;
  far.eye *= 2.0F;
  shading::setCamera(s, far);
  CHECK(s.lineState.lineWidth == Approx(2.0F));
  CHECK(s.state.offsetFactor == Approx(3.0F));
}

TEST_CASE("k / 255 is q + fma(-q, 255, k) / 255 with q = k (1 / 255), for every byte k", "[shading][tam]") {
  // The 2D-array sampler's AVX2 path converts texels this way (sample_linear_array.hpp): it must
  // give the division's bits for all 256 values, or the SIMD and scalar images would differ.
  const float inverse = 1.0F / 255.0F;
  for (int k = 0; k < 256; ++k) {
    const auto x = static_cast<float>(k);
    const float q = x * inverse;
    const float corrected = std::fma(std::fma(-q, 255.0F, x), inverse, q);
    INFO(k);
    CHECK(corrected == x / 255.0F);
  }
}

TEST_CASE("TAM hatching: the tone curve leaves bare paper exactly where n.l >= --paper-above", "[shading][tam]") {
  // styles.glsl tamTone: x = 0 for p >= paperAbove, the map's tone 0, which is white paper at
  // every level; so every pixel whose diffuse term (the same varyings, the same math: the
  // `diffuse` debug style) is at least paperAbove is 255. With the plain ramp (1) they are not.
  const preprocess::Mesh& horse = test::sharedMesh("horse");
  auto render = [&](shading::Style style, float paperAbove) {
    shading::SceneOptions o;
    o.width = 320, o.height = 240;
    o.style = style;
    o.camera.up = shading::UpAxis::Z;
    o.camera.azimuthDeg = 90, o.camera.elevationDeg = 10;
    o.paperAbove = paperAbove;
    return shading::renderCpu(shading::makeScene(horse, o));
  };
  const raster::Framebuffer diffuse = render(shading::Style::Diffuse, 0.75F);
  for (const float a : {0.75F, 0.5F, 1.0F}) {
    INFO("paper above " << a);
    const raster::Framebuffer pencil = render(shading::Style::Pencil, a);
    std::size_t lit = 0, bare = 0, hatched = 0, dark = 0;
    for (std::size_t i = 0; i < pencil.colours().size(); ++i) {
      if (pencil.primitiveIdStorage()[i] == raster::kNoPrimitive) continue;
      REQUIRE(pencil.primitiveIdStorage()[i] == diffuse.primitiveIdStorage()[i]);
      const int p = diffuse.colours()[i][0]; // round(255 p)
      if (p >= static_cast<int>(std::ceil(255 * a + 1))) ++lit, bare += pencil.colours()[i][0] == 255;
      if (p <= static_cast<int>(std::floor(255 * a / 4))) ++dark, hatched += pencil.colours()[i][0] < 200;
    }
    INFO(lit << " lit pixels, " << bare << " bare; " << dark << " dark, " << hatched << " hatched");
    if (a < 1.0F) {
      REQUIRE(lit > 500);
      CHECK(bare == lit);
    }
    CHECK(hatched * 2 > dark); // the shadows are hatched
  }
  const raster::Framebuffer ramp = render(shading::Style::Pencil, 1.0F);
  std::size_t marked = 0;
  for (std::size_t i = 0; i < ramp.colours().size(); ++i)
    marked += ramp.primitiveIdStorage()[i] != raster::kNoPrimitive && diffuse.colours()[i][0] >= 193 &&
              ramp.colours()[i][0] < 255;
  CHECK(marked > 500); // the plain ramp marks the lit side: the check above can fail
}

TEST_CASE("Graphite: untouched valleys, layering towards the grade's blackest, softer darker", "[shading][tam]") {
  CHECK(shading::parsePencilGrade("6H") == 0);
  CHECK(shading::parsePencilGrade("H") == 5);
  CHECK(shading::parsePencilGrade("F") == 6);
  CHECK(shading::parsePencilGrade("HB") == 7);
  CHECK(shading::parsePencilGrade("2B") == 9);
  CHECK(shading::parsePencilGrade("8B") == 15);
  for (int g = 0; g < shading::kPencilGrades; ++g) CHECK(shading::parsePencilGrade(shading::pencilGradeName(g)) == g);
  CHECK_THROWS_WITH(shading::parsePencilGrade("9B"), Catch::Contains("6H .. H, F, HB, B .. 8B"));
  CHECK_THROWS_WITH(shading::parsePencilGrade("1H"), Catch::Contains("found '1H'"));
  for (int g = 0; g < shading::kPencilGrades; ++g) {
    INFO(shading::pencilGradeName(g));
    const shading::Graphite lead = shading::Graphite::ofGrade(g);
    // No coverage, no pressure: nothing. Paper lower than the lead reaches: nothing, exactly.
    CHECK(lead.apply(0.7F, 0.0F, 1.0F, 1.0F) == 0.7F);
    CHECK(lead.apply(0.7F, 1.0F, 0.0F, 1.0F) == 0.7F);
    CHECK(lead.apply(1.0F, 1.0F, 0.5F, 1.0F - 0.5F * lead.reach - 1e-3F) == 1.0F);
    // Pass after pass on a peak: I_k = (1 - b) + b (1 - fill c)^k, never past 1 - b.
    float intensity = 1.0F;
    for (int k = 1; k <= 40; ++k) {
      const float before = intensity;
      intensity = lead.apply(intensity, 0.8F, 1.0F, 1.0F);
      const double expected = (1.0 - lead.blackest) + lead.blackest * std::pow(1.0 - lead.fill * 0.8, k);
      CHECK(intensity == Approx(expected).margin(1e-5));
      CHECK(intensity <= before);
      CHECK(intensity >= 1.0F - lead.blackest - 1e-6F);
    }
    // Lighter pressure marks less, and only higher paper.
    CHECK(lead.apply(1.0F, 1.0F, 0.4F, 0.8F) > lead.apply(1.0F, 1.0F, 1.0F, 0.8F));
    if (g > 0) { // a softer lead: deeper, fuller, blacker
      const shading::Graphite harder = shading::Graphite::ofGrade(g - 1);
      CHECK(lead.reach > harder.reach);
      CHECK(lead.fill > harder.fill);
      CHECK(lead.blackest > harder.blackest);
      for (const float h : {0.55F, 0.7F, 0.85F, 1.0F})
        CHECK(lead.apply(1.0F, 1.0F, 0.9F, h) <= harder.apply(1.0F, 1.0F, 0.9F, h));
    }
  }
}

TEST_CASE("Graphite maps: each grade's tones on target, never past its blackest, harder lighter", "[shading][tam]") {
  float previousDarkest = 2.0F;
  for (const char* grade : {"6H", "HB", "8B"}) {
    INFO(grade);
    shading::TamParams p;
    p.size = 64, p.grade = shading::parsePencilGrade(grade);
    const shading::TonalArtMap m = shading::makeTonalArtMap(p);
    const float floor = 1.0F - shading::Graphite::ofGrade(p.grade).blackest;
    for (int t = 1; t <= shading::kTamTones; ++t)
      for (int l = 0; l < m.params.drawnLevels; ++l) {
        for (float v : m.images[t][l]) REQUIRE(v >= floor - 1e-6F);
        // Within half the largest stroke's darkening at that level: 0.65 n long, 2.4 texels wide,
        // at most the grade's blackest, over n^2 texels.
        const double n = m.levelSize(l);
        INFO("tone " << t << " level " << l);
        CHECK(std::abs(m.mean(t, l) - m.target(t)) <= 0.5 * 0.65 * n * 2.4 * (1.0 - floor) / (n * n));
      }
    // The darkest tone's target: 1 - (1 - darkest) b / b(8B), so an 8B map keeps darkest itself.
    CHECK(m.target(shading::kTamTones) < previousDarkest);
    previousDarkest = m.target(shading::kTamTones);
  }
  CHECK(previousDarkest == Approx(shading::TamParams{}.darkest).margin(1e-6));
  // The same grade and paper, the same map; another paper, another.
  shading::TamParams p;
  p.size = 64;
  const shading::TonalArtMap a = shading::makeTonalArtMap(p);
  CHECK(shading::makeTonalArtMap(p).images == a.images);
  p.tooth = 8;
  CHECK(shading::makeTonalArtMap(p).images != a.images);
  p.tooth = 0.5F;
  CHECK_THROWS_WITH(shading::makeTonalArtMap(p), Catch::Contains("paper tooth"));
  p.tooth = 4, p.toothDepth = 1.5F;
  CHECK_THROWS_WITH(shading::makeTonalArtMap(p), Catch::Contains("depth in [0, 1]"));
}

TEST_CASE("The built-in default map is the map drawn now, level for level", "[shading][tam]") {
  REQUIRE(shading::tonalArtMapBuiltIn()); // this test program links it, as nprt does
  const std::string builtIn = shading::tonalArtMapBytes(*shading::tonalArtMapTexture());
  CHECK(builtIn == shading::tonalArtMapBytes(defaultMap().texture()));
  // Other parameters are never the built-in map.
  shading::TamParams p;
  p.size = 64;
  CHECK(shading::tonalArtMapBytes(*shading::tonalArtMapTexture(p)) != builtIn);
}
