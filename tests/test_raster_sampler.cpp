// The specialised samplers, each one template over the lane type (lanes.hpp), at both widths
// (compiled here for AVX2, as the CPU backend's second build is) against the reference
// (texture.cpp, GL 4.6 §8.14): the 3D one (sample_linear3d.hpp), sample() (width 1) and sample8
// (width 8), against sampleLevel, and the 2D-array one's sampleLod at width 8
// (sample_linear_array.hpp; width 1 in test_tam.cpp) against textureLod, for random coordinates:
// inside, on texel centres and edges, far outside (REPEAT's wrap and CLAMP_TO_EDGE's clamp, where
// the two texels of a pair are not neighbours in memory), and not finite; on power-of-two and
// other sizes, at every level.

#include "nprt/core/random.hpp"
#include "nprt/raster/texture.hpp"

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <catch2/catch.hpp>

#include <immintrin.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <vector>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define NPRT_BUILD_AVX2 1
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#include "nprt/raster/sample_linear3d.hpp"
#include "nprt/raster/sample_linear_array.hpp"
namespace {
// Compiled for AVX2 (a baseline function cannot inline it): lane l of out[c] is channel c of lane l.
void sampleWide(const nprt::raster::LinearSampler3D& s, const float (&str)[3][8], float (&out)[4][8]) {
  using L = nprt::raster::Lanes<8>;
  L::Float c[4];
  s.sample8(L::load(str[0]), L::load(str[1]), L::load(str[2]), c);
  for (int k = 0; k < 4; ++k) _mm256_storeu_ps(out[k], c[k].v);
}
glm::vec4 sampleOne(const nprt::raster::LinearSampler3D& s, glm::vec3 str) { return s.sample(str); }
void sampleArrayWide(const nprt::raster::LinearSamplerArray& s, const float (&str)[3][8], const float (&lod)[8],
                     float (&out)[4][8]) {
  using L = nprt::raster::Lanes<8>;
  L::Float c[4];
  s.sampleLod<L>(L::load(str[0]), L::load(str[1]), L::load(str[2]), L::load(lod), c);
  for (int k = 0; k < 4; ++k) _mm256_storeu_ps(out[k], c[k].v);
}
} // namespace
#pragma GCC pop_options
#define NPRT_TEST_WIDE_SAMPLER 1
#endif

#if defined(NPRT_TEST_WIDE_SAMPLER)
using namespace nprt;
using namespace nprt::raster;

namespace {

// The same bits, or both NaN: which NaN operand an operation passes on is not fixed (IEEE 754-2019
// §6.2.3 leaves it open, and x86 passes on the first while the compiler may commute a product's
// operands), and every NaN converts to the same colour (toUnorm8: 0).
bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b)); }

// A coordinate along an axis of n texels: mostly inside, often on a texel centre or edge (u - 1/2
// an integer, or the last texel's), sometimes far outside, now and then not finite.
float randomCoord(SplitMix64& rng, int n) {
  const double r = rng.uniform();
  if (r < 0.02) return std::numeric_limits<float>::quiet_NaN();
  if (r < 0.03) return r < 0.025 ? INFINITY : -INFINITY;
  if (r < 0.25) return static_cast<float>((std::floor(rng.uniform(-2, n + 2)) + (rng.uniform() < 0.5 ? 0.5 : 0.0)) / n);
  if (r < 0.35) return static_cast<float>(rng.uniform(-40, 40));
  return static_cast<float>(rng.uniform(-0.1, 1.1));
}

} // namespace

TEST_CASE("3D sampler at both widths: sample and sample8 give sampleLevel's bits") {
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
    WARN("no AVX2 and FMA here: the wide sampler does not run on this CPU, nothing to compare");
    return;
  }
  SplitMix64 rng{8};
  struct Case {
    int w, h, d;
    Wrap s, t, r;
  };
  const Case cases[] = {{16, 8, 6, Wrap::Repeat, Wrap::Repeat, Wrap::ClampToEdge}, // the hatch texture's modes
                        {5, 7, 3, Wrap::ClampToEdge, Wrap::ClampToEdge, Wrap::ClampToEdge},
                        {1, 4, 2, Wrap::Repeat, Wrap::ClampToEdge, Wrap::Repeat},
                        {32, 1, 1, Wrap::ClampToEdge, Wrap::Repeat, Wrap::ClampToEdge}};
  for (const Case& c : cases) {
    std::vector<std::uint8_t> texels(static_cast<std::size_t>(c.w) * c.h * c.d);
    for (std::uint8_t& t : texels) t = static_cast<std::uint8_t>(rng.next() & 0xFF);
    const Texture tex(TextureTarget::Tex3D, TextureFormat::R8, c.w, c.h, c.d, texels);
    Sampler smp;
    smp.wrapS = c.s, smp.wrapT = c.t, smp.wrapR = c.r;
    const std::optional<LinearSampler3D> sampler = LinearSampler3D::of(tex, smp);
    REQUIRE(sampler);
    std::size_t wrapped = 0;
    for (int group = 0; group < 3000; ++group) {
      float str[3][8], out[4][8];
      for (int l = 0; l < 8; ++l) {
        str[0][l] = randomCoord(rng, c.w), str[1][l] = randomCoord(rng, c.h), str[2][l] = randomCoord(rng, c.d);
        // Whole groups inside one texel row now and then: every lane's pair side by side.
        if (group % 4 == 0) str[0][l] = static_cast<float>(rng.uniform(0.6, c.w - 0.6) / c.w);
        const float u = str[0][l] * static_cast<float>(c.w) - 0.5F;
        wrapped += std::isfinite(u) && (u < 0.0F || u >= static_cast<float>(c.w - 1));
      }
      sampleWide(*sampler, str, out);
      for (int l = 0; l < 8; ++l) {
        const glm::vec3 p{str[0][l], str[1][l], str[2][l]};
        const glm::vec4 ref = sampleLevel(tex, smp, 0, true, p), one = sampleOne(*sampler, p);
        INFO("size " << c.w << "x" << c.h << "x" << c.d << " group " << group << " lane " << l << " at " << p.x << ", "
                     << p.y << ", " << p.z);
        for (int k = 0; k < 4; ++k) {
          INFO("channel " << k);
          REQUIRE(sameBits(one[k], ref[k]));
          REQUIRE(sameBits(out[k][l], ref[k]));
        }
      }
    }
    CHECK(wrapped > 100); // lanes whose two texels along s are not neighbours were there
  }
}

TEST_CASE("2D-array sampler at width 8: sampleLod gives textureLod's bits") {
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
    WARN("no AVX2 and FMA here: the wide sampler does not run on this CPU, nothing to compare");
    return;
  }
  SplitMix64 rng{9};
  const int w = 32, h = 16, layers = 3;
  std::vector<std::uint8_t> texels(static_cast<std::size_t>(w) * h * layers * 4);
  for (std::uint8_t& t : texels) t = static_cast<std::uint8_t>(rng.next() & 0xFF);
  Texture tex(TextureTarget::Tex2DArray, TextureFormat::RGBA8, w, h, layers, texels);
  tex.generateMipmaps(); // levels down to 1 x 1: pairs wrap at every texel of the last ones
  Sampler smp;
  smp.minFilter = Filter::LinearMipmapLinear, smp.magFilter = Filter::Linear;
  const std::optional<LinearSamplerArray> sampler = LinearSamplerArray::of(tex, smp);
  REQUIRE(sampler);
  for (int group = 0; group < 6000; ++group) {
    float str[3][8], lod[8], out[4][8];
    for (int l = 0; l < 8; ++l) {
      str[0][l] = randomCoord(rng, w), str[1][l] = randomCoord(rng, h);
      str[2][l] = static_cast<float>(rng.uniform(-0.7, layers - 0.3));
      // Whole groups at one level now and then, inside a row: every lane's pair side by side.
      lod[l] = group % 4 == 0 ? 0.0F : static_cast<float>(rng.uniform(-2, 7));
      if (group % 4 == 0) str[0][l] = static_cast<float>(rng.uniform(0.6, w - 0.6) / w);
      if (group % 3 == 0) lod[l] = std::floor(lod[l]);
      if (group % 97 == 0 && l == 3) lod[l] = std::numeric_limits<float>::quiet_NaN();
    }
    sampleArrayWide(*sampler, str, lod, out);
    for (int l = 0; l < 8; ++l) {
      const glm::vec3 p{str[0][l], str[1][l], str[2][l]};
      const glm::vec4 ref = textureLod(tex, smp, p, lod[l]);
      INFO("group " << group << " lane " << l << " at " << p.x << ", " << p.y << ", " << p.z << " lod " << lod[l]);
      for (int k = 0; k < 4; ++k) {
        INFO("channel " << k);
        REQUIRE(sameBits(out[k][l], ref[k]));
      }
    }
  }
}
#endif
