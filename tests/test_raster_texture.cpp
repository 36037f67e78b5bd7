// Texture sampling against an independent double-precision evaluation of the spec's formulas
// (GL 4.6 §8.14): every target, format, filter and wrap mode at random coordinates.

#include "nprt/raster/round.hpp"
#include "nprt/raster/texture.hpp"
#include "raster_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace nprt::raster;
using nprt::test::Rng;

namespace {
int wrapRef(Wrap w, long i, long n) {
  const long m = ((i % n) + n) % n;
  if (w == Wrap::Repeat) return static_cast<int>(m);
  if (w == Wrap::ClampToEdge) return static_cast<int>(std::clamp(i, 0L, n - 1));
  const long t = ((i % (2 * n)) + 2 * n) % (2 * n) - n; // mirror(tmod(i, 2n) - n)
  return static_cast<int>((n - 1) - (t >= 0 ? t : -(1 + t)));
}

struct RefTex {
  const Texture& tex;
  double texel(int level, int i, int j, int k, int ch) const {
    const TextureLevel& l = tex.level(level);
    const int c = tex.channels();
    if (c == 1 && ch > 0) return ch == 3 ? 1.0 : 0.0;
    return l.texels[((static_cast<std::size_t>(k) * l.height + j) * l.width + i) * c + ch] / 255.0;
  }
  // The formula of §8.14.2 in double.
  double sample(const Sampler& s, int level, bool linear, double sc, double tc, double rc, int ch) const {
    const TextureLevel& l = tex.level(level);
    const bool is3D = tex.target() == TextureTarget::Tex3D;
    const int layer = tex.target() == TextureTarget::Tex2DArray
                          ? static_cast<int>(std::clamp(std::floor(rc + 0.5), 0.0, l.depth - 1.0))
                          : 0;
    const double u = sc * l.width, v = tc * l.height, w = rc * l.depth;
    if (!linear) {
      const int i = wrapRef(s.wrapS, static_cast<long>(std::floor(u)), l.width),
                j = wrapRef(s.wrapT, static_cast<long>(std::floor(v)), l.height);
      const int k = is3D ? wrapRef(s.wrapR, static_cast<long>(std::floor(w)), l.depth) : layer;
      return texel(level, i, j, k, ch);
    }
    const long i0 = static_cast<long>(std::floor(u - 0.5)), j0 = static_cast<long>(std::floor(v - 0.5)),
               k0 = static_cast<long>(std::floor(w - 0.5));
    const double a = u - 0.5 - std::floor(u - 0.5), b = v - 0.5 - std::floor(v - 0.5),
                 g = w - 0.5 - std::floor(w - 0.5);
    auto plane = [&](int k) {
      const int ia = wrapRef(s.wrapS, i0, l.width), ib = wrapRef(s.wrapS, i0 + 1, l.width);
      const int ja = wrapRef(s.wrapT, j0, l.height), jb = wrapRef(s.wrapT, j0 + 1, l.height);
      return (1 - a) * (1 - b) * texel(level, ia, ja, k, ch) + a * (1 - b) * texel(level, ib, ja, k, ch) +
             (1 - a) * b * texel(level, ia, jb, k, ch) + a * b * texel(level, ib, jb, k, ch);
    };
    if (!is3D) return plane(layer);
    return (1 - g) * plane(wrapRef(s.wrapR, k0, l.depth)) + g * plane(wrapRef(s.wrapR, k0 + 1, l.depth));
  }
};

Texture randomTexture(TextureTarget target, TextureFormat format, int w, int h, int d, Rng& rng) {
  const int c = format == TextureFormat::R8 ? 1 : 4;
  const int depth = target == TextureTarget::Tex2D ? 1 : d;
  std::vector<std::uint8_t> texels(static_cast<std::size_t>(w) * h * depth * c);
  for (auto& t : texels) t = static_cast<std::uint8_t>(rng.next() & 0xff);
  return Texture(target, format, w, h, depth, std::move(texels));
}

// Distance of a coordinate, in texels, to the nearest boundary where floor() changes.
double boundaryDistance(double u, bool linear) {
  const double x = linear ? u - 0.5 : u;
  return std::min(x - std::floor(x), std::ceil(x) - x);
}
} // namespace

TEST_CASE("Sampling: every target, format, filter and wrap mode against the spec in double", "[raster][texture]") {
  Rng rng{5};
  const Wrap wraps[] = {Wrap::Repeat, Wrap::ClampToEdge, Wrap::MirroredRepeat};
  for (TextureTarget target : {TextureTarget::Tex2D, TextureTarget::Tex2DArray, TextureTarget::Tex3D})
    for (TextureFormat format : {TextureFormat::R8, TextureFormat::RGBA8})
      for (bool linear : {false, true})
        for (Wrap wrap : wraps) {
          INFO("target " << int(target) << " format " << int(format) << " linear " << linear << " wrap " << int(wrap));
          const Texture tex = randomTexture(target, format, 7, 12, 5, rng); // sizes not powers of two
          const RefTex ref{tex};
          Sampler s;
          s.minFilter = s.magFilter = linear ? Filter::Linear : Filter::Nearest;
          s.wrapS = wrap, s.wrapT = wraps[(int(wrap) + 1) % 3], s.wrapR = wraps[(int(wrap) + 2) % 3];
          double worst = 0;
          for (int n = 0; n < 2000; ++n) {
            const glm::vec3 c(
                static_cast<float>(rng.uniform(-2.5, 3.5)), static_cast<float>(rng.uniform(-2.5, 3.5)),
                static_cast<float>(target == TextureTarget::Tex2DArray ? rng.uniform(-1, 6) : rng.uniform(-2.5, 3.5)));
            // NEAREST jumps at texel boundaries: skip coordinates within float rounding of one.
            if (!linear && (boundaryDistance(c.x * 7.0, false) < 1e-4 || boundaryDistance(c.y * 12.0, false) < 1e-4 ||
                            (target == TextureTarget::Tex3D && boundaryDistance(c.z * 5.0, false) < 1e-4)))
              continue;
            if (target == TextureTarget::Tex2DArray && boundaryDistance(c.z + 0.5, false) < 1e-4) continue;
            const glm::vec4 got = sampleLevel(tex, s, 0, linear, c);
            for (int ch = 0; ch < 4; ++ch)
              worst = std::max(worst, std::abs(got[ch] - ref.sample(s, 0, linear, c.x, c.y, c.z, ch)));
          }
          // float: |u| < 50 texels, so alpha carries an error below 50 * 2^-24; four weights.
          CHECK(worst < 2e-5);
        }
}

TEST_CASE("Mipmaps: level selection and LINEAR_MIPMAP_LINEAR blending by lambda", "[raster][texture]") {
  Rng rng{11};
  Texture tex = randomTexture(TextureTarget::Tex2D, TextureFormat::RGBA8, 32, 16, 1, rng);
  tex.generateMipmaps();
  REQUIRE(tex.levelCount() == 6); // 32x16, 16x8, 8x4, 4x2, 2x1, 1x1
  CHECK(tex.level(5).width == 1);
  // Box filter: a level-1 texel is the rounded mean of its four level-0 texels.
  const auto& l0 = tex.level(0).texels;
  const int sum = l0[0] + l0[4] + l0[32 * 4] + l0[33 * 4];
  CHECK(tex.level(1).texels[0] == (sum + 2) / 4);
  const RefTex ref{tex};
  Sampler s;
  s.magFilter = Filter::Linear;
  const glm::vec3 c(0.3F, 0.7F, 0.0F);
  for (float lambda : {-1.0F, 0.0F, 0.25F, 0.5F, 0.75F, 1.0F, 1.6F, 2.5F, 4.99F, 7.0F}) {
    INFO("lambda " << lambda);
    s.minFilter = Filter::LinearMipmapLinear;
    const glm::vec4 a = textureLod(tex, s, c, lambda);
    double expect;
    if (lambda <= 0)
      expect = ref.sample(s, 0, true, c.x, c.y, 0, 0);
    else if (lambda >= 5)
      expect = ref.sample(s, 5, true, c.x, c.y, 0, 0);
    else {
      const int d = static_cast<int>(std::floor(lambda));
      const double f = lambda - d;
      expect = (1 - f) * ref.sample(s, d, true, c.x, c.y, 0, 0) + f * ref.sample(s, d + 1, true, c.x, c.y, 0, 0);
    }
    CHECK(a.r == Approx(expect).margin(1e-5));
    s.minFilter = Filter::NearestMipmapNearest;
    // c = 0.5 for LINEAR magnification with a NEAREST_MIPMAP minification filter (GL 4.6 §8.14).
    const int d = lambda <= 0.5F ? 0 : std::min(5, static_cast<int>(std::ceil(lambda + 0.5)) - 1);
    const bool magnify = lambda <= 0.5F;
    CHECK(textureLod(tex, s, c, lambda).r == Approx(ref.sample(s, d, magnify, c.x, c.y, 0, 0)).margin(1e-6));
  }
}

TEST_CASE("Texture LOD from derivatives: rho in texels of level 0", "[raster][texture]") {
  Rng rng{3};
  const Texture tex = randomTexture(TextureTarget::Tex2D, TextureFormat::R8, 64, 32, 1, rng);
  // One texel per pixel in x: lambda = 0; four per pixel: lambda = 2.
  CHECK(textureLambda(tex, {1.0F / 64, 0, 0}, {0, 1.0F / 32, 0}) == Approx(0.0).margin(1e-6));
  CHECK(textureLambda(tex, {4.0F / 64, 0, 0}, {0, 1.0F / 32, 0}) == Approx(2.0).margin(1e-6));
  CHECK(textureLambda(tex, {3.0F / 64, 4.0F / 32, 0}, {0, 1.0F / 32, 0}) == Approx(std::log2(5.0)).margin(1e-6));
}

TEST_CASE("fusedMultiplyAdd is the correctly rounded fmaf", "[raster][round]") {
  Rng rng{77};
  int wrong = 0;
  for (int i = 0; i < 200000; ++i) {
    // Products and addends of similar and very different magnitudes, and near-cancellations.
    const float a = static_cast<float>(rng.uniform(-4, 4) * std::ldexp(1.0, static_cast<int>(rng.next() % 40) - 20));
    const float b = static_cast<float>(rng.uniform(-4, 4) * std::ldexp(1.0, static_cast<int>(rng.next() % 40) - 20));
    const float c =
        (i % 3 == 0) ? -a * b * (1.0F + static_cast<float>(rng.uniform(-1e-6, 1e-6)))
                     : static_cast<float>(rng.uniform(-4, 4) * std::ldexp(1.0, static_cast<int>(rng.next() % 40) - 20));
    wrong += nprt::raster::fusedMultiplyAdd(a, b, c) != std::fma(a, b, c);
  }
  CHECK(wrong == 0);
}
