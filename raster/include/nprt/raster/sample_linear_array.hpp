#pragma once
// textureLod() of an RGBA8 2D array texture with its mip chain, LINEAR magnification and
// LINEAR_MIPMAP_LINEAR minification, REPEAT on power-of-two sizes in s and t: the tonal art map.
// The same formulas and float operations, in the same order, as textureLod and sampleLevel
// (texture.cpp; GL 4.6 §8.14.2-8.14.3), so the same bits, specialised at set-up: REPEAT is a
// mask, the texels are gathered as 32-bit words (Texture::packedTexels) and the AVX2 build
// filters 8 lanes at once.
//
// Per sample: lambda <= 0 (or NaN) magnifies: level 0; lambda >= q: level q; else levels
// d = floor(lambda) and d + 1 blended by f = lambda - d as (1 - f) a + f b, which for f = 0 is
// a exactly (1 a + 0 b, b finite), so a whole lambda costs one level. Within a level: layer =
// clamp(floor(r + 1/2), 0, layers - 1) (eq. 8.3), u = size s - 1/2, i0 = floor(u) & mask,
// i1 = (floor(u) + 1) & mask, alpha = u - floor(u), the same in t; the four texels weighted
// ((1-a)(1-b), a(1-b), (1-a)b, ab) and summed left to right, each channel texel / 255.

#include "nprt/raster/isa.hpp"
#include "nprt/raster/texture.hpp"

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cmath>
#include <cstdint>
#include <optional>

#if defined(NPRT_BUILD_AVX2)
#include <immintrin.h>
#endif

namespace nprt::raster {
inline namespace NPRT_ISA {

class LinearSamplerArray {
public:
  static constexpr int kMaxLevels = 16;

  /// The specialised sampler for (tex, smp), or nothing when its case is not this one.
  static std::optional<LinearSamplerArray> of(const Texture& tex, const Sampler& smp) {
    if (tex.target() != TextureTarget::Tex2DArray || tex.format() != TextureFormat::RGBA8) return std::nullopt;
    if (smp.minFilter != Filter::LinearMipmapLinear || smp.magFilter != Filter::Linear) return std::nullopt;
    if (smp.wrapS != Wrap::Repeat || smp.wrapT != Wrap::Repeat || tex.levelCount() > kMaxLevels) return std::nullopt;
    LinearSamplerArray s;
    s.texels_ = tex.packedTexels().data();
    s.q_ = tex.levelCount() - 1;
    for (int l = 0; l < tex.levelCount(); ++l) {
      const TextureLevel& v = tex.level(l);
      if ((v.width & (v.width - 1)) != 0 || (v.height & (v.height - 1)) != 0) return std::nullopt;
      s.width_[l] = v.width, s.height_[l] = v.height, s.layers_ = v.depth;
      s.offset_[l] = static_cast<int>(tex.levelOffsets()[static_cast<std::size_t>(l)]);
    }
    return s;
  }

  glm::vec4 sampleLod(glm::vec3 str, float lambda) const {
    if (!(lambda > 0.0F)) return level(0, str);
    if (lambda >= static_cast<float>(q_)) return level(q_, str);
    const float fl = std::floor(lambda);
    const int d = static_cast<int>(fl);
    const float f = lambda - fl;
    const glm::vec4 a = level(d, str);
    if (f == 0.0F) return a;
    return (1 - f) * a + f * level(d + 1, str);
  }

#if defined(NPRT_BUILD_AVX2)
  /// Eight lanes at once, each channel as sampleLod() computes it.
  void sampleLod8(__m256 s, __m256 t, __m256 r, __m256 lambda, __m256 (&out)[4]) const {
    const __m256 zero = _mm256_setzero_ps(), qf = _mm256_set1_ps(static_cast<float>(q_));
    const __m256 minify = _mm256_cmp_ps(lambda, zero, _CMP_GT_OQ); // false for NaN
    const __m256 top = _mm256_cmp_ps(lambda, qf, _CMP_GE_OQ);
    const __m256 fl = _mm256_floor_ps(lambda);
    // d: 0 when magnifying, q at the top, else floor(lambda); f: 0 unless strictly between.
    __m256 d = _mm256_blendv_ps(zero, fl, minify);
    d = _mm256_blendv_ps(d, qf, top);
    const __m256 between = _mm256_andnot_ps(top, minify);
    const __m256 f = _mm256_and_ps(_mm256_sub_ps(lambda, fl), between);
    const __m256i di = _mm256_cvttps_epi32(d);
    level8(di, s, t, r, out);
    const __m256 blend = _mm256_cmp_ps(f, zero, _CMP_NEQ_UQ);
    if (_mm256_movemask_ps(blend) == 0) return;
    __m256 b[4];
    level8(_mm256_min_epi32(_mm256_add_epi32(di, _mm256_set1_epi32(1)), _mm256_set1_epi32(q_)), s, t, r, b);
    const __m256 nf = _mm256_sub_ps(_mm256_set1_ps(1.0F), f);
    for (int c = 0; c < 4; ++c)
      out[c] = _mm256_blendv_ps(out[c], _mm256_add_ps(_mm256_mul_ps(nf, out[c]), _mm256_mul_ps(f, b[c])), blend);
  }
#endif

private:
  /// std::floor to int as sampleLevel's floorToInt: non-finite -> 0, else clamped to +-2^30.
  static int floorToInt(float u) {
    if (!std::isfinite(u)) return 0;
    return static_cast<int>(std::fmin(std::fmax(std::floor(u), -1073741824.0F), 1073741824.0F));
  }

  glm::vec4 level(int l, glm::vec3 str) const {
    const int w = width_[l], h = height_[l];
    const int layer = std::min(std::max(floorToInt(str.z + 0.5F), 0), layers_ - 1);
    const float us = str.x * static_cast<float>(w) - 0.5F, vs = str.y * static_cast<float>(h) - 0.5F;
    const int i0 = floorToInt(us), j0 = floorToInt(vs);
    const float alpha = us - std::floor(us), beta = vs - std::floor(vs);
    const std::uint32_t* p = texels_ + offset_[l] + static_cast<std::size_t>(layer) * w * h;
    const std::uint32_t* r0 = p + static_cast<std::size_t>(j0 & (h - 1)) * w;
    const std::uint32_t* r1 = p + static_cast<std::size_t>((j0 + 1) & (h - 1)) * w;
    const std::uint32_t t00 = r0[i0 & (w - 1)], t10 = r0[(i0 + 1) & (w - 1)];
    const std::uint32_t t01 = r1[i0 & (w - 1)], t11 = r1[(i0 + 1) & (w - 1)];
    const float w00 = (1 - alpha) * (1 - beta), w10 = alpha * (1 - beta), w01 = (1 - alpha) * beta, w11 = alpha * beta;
    glm::vec4 out;
    for (int c = 0; c < 4; ++c) {
      auto ch = [c](std::uint32_t x) { return static_cast<int>((x >> (8 * c)) & 255u) / 255.0F; };
      out[c] = w00 * ch(t00) + w10 * ch(t10) + w01 * ch(t01) + w11 * ch(t11);
    }
    return out;
  }

#if defined(NPRT_BUILD_AVX2)
  static __m256i floorToInt8(__m256 u, __m256& floored) {
    floored = _mm256_floor_ps(u);
    const __m256 absMask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7FFFFFFF));
    const __m256 finite = _mm256_cmp_ps(_mm256_and_ps(u, absMask), _mm256_set1_ps(INFINITY), _CMP_LT_OQ);
    const __m256 clamped =
        _mm256_min_ps(_mm256_max_ps(floored, _mm256_set1_ps(-1073741824.0F)), _mm256_set1_ps(1073741824.0F));
    return _mm256_and_si256(_mm256_cvttps_epi32(clamped), _mm256_castps_si256(finite));
  }

  void level8(__m256i l, __m256 s, __m256 t, __m256 r, __m256 (&out)[4]) const {
    const __m256i w = _mm256_i32gather_epi32(width_, l, 4), h = _mm256_i32gather_epi32(height_, l, 4);
    const __m256i base = _mm256_i32gather_epi32(offset_, l, 4);
    const __m256i one = _mm256_set1_epi32(1), wm = _mm256_sub_epi32(w, one), hm = _mm256_sub_epi32(h, one);
    __m256 ignored;
    const __m256i layer = _mm256_min_epi32(
        _mm256_max_epi32(floorToInt8(_mm256_add_ps(r, _mm256_set1_ps(0.5F)), ignored), _mm256_setzero_si256()),
        _mm256_set1_epi32(layers_ - 1));
    const __m256 us = _mm256_sub_ps(_mm256_mul_ps(s, _mm256_cvtepi32_ps(w)), _mm256_set1_ps(0.5F));
    const __m256 vs = _mm256_sub_ps(_mm256_mul_ps(t, _mm256_cvtepi32_ps(h)), _mm256_set1_ps(0.5F));
    __m256 fu, fv;
    const __m256i i0 = floorToInt8(us, fu), j0 = floorToInt8(vs, fv);
    const __m256 a = _mm256_sub_ps(us, fu), b = _mm256_sub_ps(vs, fv);
    const __m256i plane = _mm256_add_epi32(base, _mm256_mullo_epi32(layer, _mm256_mullo_epi32(w, h)));
    const __m256i row0 = _mm256_add_epi32(plane, _mm256_mullo_epi32(_mm256_and_si256(j0, hm), w));
    const __m256i row1 =
        _mm256_add_epi32(plane, _mm256_mullo_epi32(_mm256_and_si256(_mm256_add_epi32(j0, one), hm), w));
    const __m256i c0 = _mm256_and_si256(i0, wm), c1 = _mm256_and_si256(_mm256_add_epi32(i0, one), wm);
    const int* texels = reinterpret_cast<const int*>(texels_);
    const __m256i t00 = _mm256_i32gather_epi32(texels, _mm256_add_epi32(row0, c0), 4);
    const __m256i t10 = _mm256_i32gather_epi32(texels, _mm256_add_epi32(row0, c1), 4);
    const __m256i t01 = _mm256_i32gather_epi32(texels, _mm256_add_epi32(row1, c0), 4);
    const __m256i t11 = _mm256_i32gather_epi32(texels, _mm256_add_epi32(row1, c1), 4);
    const __m256 onef = _mm256_set1_ps(1.0F);
    const __m256 na = _mm256_sub_ps(onef, a), nb = _mm256_sub_ps(onef, b);
    const __m256 w00 = _mm256_mul_ps(na, nb), w10 = _mm256_mul_ps(a, nb), w01 = _mm256_mul_ps(na, b),
                 w11 = _mm256_mul_ps(a, b);
    const __m256 k255 = _mm256_set1_ps(255.0F), inverse = _mm256_set1_ps(1.0F / 255.0F);
    const __m256i byte = _mm256_set1_epi32(255);
    for (int c = 0; c < 4; ++c) {
      // texel / 255 without a division: q = k (1/255), then one Newton step on the exact
      // remainder, q + fma(-q, 255, k) (1/255); for every k in 0 .. 255 this is the correctly
      // rounded k / 255 (checked exhaustively, tests/test_tam.cpp), a third of a division's cost.
      auto ch = [&](__m256i x) {
        const __m256 k = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32(x, 8 * c), byte));
        const __m256 q = _mm256_mul_ps(k, inverse);
        return _mm256_fmadd_ps(_mm256_fnmadd_ps(q, k255, k), inverse, q);
      };
      __m256 sum = _mm256_add_ps(_mm256_mul_ps(w00, ch(t00)), _mm256_mul_ps(w10, ch(t10)));
      sum = _mm256_add_ps(sum, _mm256_mul_ps(w01, ch(t01)));
      out[c] = _mm256_add_ps(sum, _mm256_mul_ps(w11, ch(t11)));
    }
  }
#endif

  const std::uint32_t* texels_ = nullptr;
  int q_ = 0, layers_ = 1;
  int width_[kMaxLevels] = {}, height_[kMaxLevels] = {}, offset_[kMaxLevels] = {};
};

} // namespace NPRT_ISA
} // namespace nprt::raster
