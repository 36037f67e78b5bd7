#pragma once
// LINEAR filtering of a 3D texture's first channel where each axis wraps by REPEAT on a
// power-of-two size or by CLAMP_TO_EDGE: the pencil style's hatch texture. The same formulas and
// the same float operations, in the same order, as sampleLevel (texture.cpp; GL 4.6 §8.14.2), so
// the same bits, specialised at set-up instead of per texel: REPEAT is a mask, the texels are
// floats already (Texture::redAsFloat), and the AVX2 build filters 8 lanes at once with gathers
// (a texel and its neighbour along s as one 8-byte element where no lane wraps or clamps there).
//
// Per sample: u = size * s, i0 = wrap(floor(u - 1/2)), i1 = wrap(i0 + 1), alpha = frac(u - 1/2), the
// same for (j, beta) and (k, gamma); plane(k) = (1-a)(1-b) t00 + a(1-b) t10 + (1-a)b t01 + ab t11,
// summed left to right; result = (1-g) plane(k0) + g plane(k1). A non-finite coordinate takes
// texel 0 and a NaN weight, as sampleLevel's floorToInt does.

#include "nprt/raster/isa.hpp"
#include "nprt/raster/lanes_avx2.hpp"
#include "nprt/raster/texture.hpp"

#include <glm/vec3.hpp>

#include <cmath>
#include <cstdint>
#include <optional>

#if defined(NPRT_BUILD_AVX2)
#include <immintrin.h>
#endif

namespace nprt::raster {
inline namespace NPRT_ISA {

class LinearSampler3D {
public:
  /// The specialised sampler for (tex, smp), or nothing when its case is not this one.
  static std::optional<LinearSampler3D> of(const Texture& tex, const Sampler& smp) {
    if (tex.target() != TextureTarget::Tex3D || tex.levelCount() != 1) return std::nullopt;
    if (smp.minFilter != Filter::Linear || smp.magFilter != Filter::Linear) return std::nullopt;
    const TextureLevel& l = tex.level(0);
    LinearSampler3D s;
    s.texels_ = tex.redAsFloat().data();
    const int size[3] = {l.width, l.height, l.depth};
    const Wrap wrap[3] = {smp.wrapS, smp.wrapT, smp.wrapR};
    for (int a = 0; a < 3; ++a) {
      s.size_[a] = size[a];
      s.sizeF_[a] = static_cast<float>(size[a]);
      const bool pow2 = (size[a] & (size[a] - 1)) == 0;
      if (wrap[a] == Wrap::Repeat && pow2)
        s.repeatMask_[a] = size[a] - 1;
      else if (wrap[a] == Wrap::ClampToEdge)
        s.repeatMask_[a] = -1;
      else
        return std::nullopt;
    }
    return s;
  }

  /// texture() of an R8 texture: (red, 0, 0, 1) per texel, filtered (the green, blue and alpha
  /// sums are formed too: they are 0 and about 1, with sampleLevel's rounding).
  glm::vec4 sample(glm::vec3 str) const {
    int i[3][2];
    float f[3];
    for (int a = 0; a < 3; ++a) {
      const float us = str[a] * sizeF_[a] - 0.5F;
      const float fl = floorExact(us);
      const int i0 = std::isfinite(us) ? static_cast<int>(std::fmin(std::fmax(fl, -1073741824.0F), 1073741824.0F)) : 0;
      f[a] = us - fl;
      i[a][0] = wrap(a, i0), i[a][1] = wrap(a, i0 + 1);
    }
    const float alpha = f[0], beta = f[1], gamma = f[2];
    const float w00 = (1 - alpha) * (1 - beta), w10 = alpha * (1 - beta), w01 = (1 - alpha) * beta, w11 = alpha * beta;
    auto plane = [&](int k) {
      const float* p = texels_ + static_cast<std::size_t>(k) * size_[0] * size_[1];
      const float* r0 = p + static_cast<std::size_t>(i[1][0]) * size_[0];
      const float* r1 = p + static_cast<std::size_t>(i[1][1]) * size_[0];
      return w00 * r0[i[0][0]] + w10 * r0[i[0][1]] + w01 * r1[i[0][0]] + w11 * r1[i[0][1]];
    };
    const float zero = w00 * 0.0F + w10 * 0.0F + w01 * 0.0F + w11 * 0.0F;
    const float one = w00 * 1.0F + w10 * 1.0F + w01 * 1.0F + w11 * 1.0F;
    const float red = (1 - gamma) * plane(i[2][0]) + gamma * plane(i[2][1]);
    return {red, (1 - gamma) * zero + gamma * zero, (1 - gamma) * zero + gamma * zero, (1 - gamma) * one + gamma * one};
  }

#if defined(NPRT_BUILD_AVX2)
  /// Eight lanes at once, each channel as sample() computes it.
  void sample8(__m256 s, __m256 t, __m256 r, __m256 (&out)[4]) const {
    const __m256 coord[3] = {s, t, r};
    __m256i i0[3], i1[3];
    __m256 f[3];
    const __m256 absMask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7FFFFFFF));
    for (int a = 0; a < 3; ++a) {
      const __m256 us = _mm256_sub_ps(_mm256_mul_ps(coord[a], _mm256_set1_ps(sizeF_[a])), _mm256_set1_ps(0.5F));
      const __m256 fl = _mm256_floor_ps(us);
      // floorToInt: non-finite -> 0, else the floor clamped to +-2^30.
      const __m256 finite = _mm256_cmp_ps(_mm256_and_ps(us, absMask), _mm256_set1_ps(INFINITY), _CMP_LT_OQ);
      const __m256 clamped =
          _mm256_min_ps(_mm256_max_ps(fl, _mm256_set1_ps(-1073741824.0F)), _mm256_set1_ps(1073741824.0F));
      const __m256i n = _mm256_and_si256(_mm256_cvttps_epi32(clamped), _mm256_castps_si256(finite));
      f[a] = _mm256_sub_ps(us, fl);
      i0[a] = wrap8(a, n);
      i1[a] = wrap8(a, _mm256_add_epi32(n, _mm256_set1_epi32(1)));
    }
    const __m256 one = _mm256_set1_ps(1.0F);
    const __m256 a = f[0], b = f[1], g = f[2];
    const __m256 na = _mm256_sub_ps(one, a), nb = _mm256_sub_ps(one, b);
    const __m256 w00 = _mm256_mul_ps(na, nb), w10 = _mm256_mul_ps(a, nb), w01 = _mm256_mul_ps(na, b),
                 w11 = _mm256_mul_ps(a, b);
    const __m256i width = _mm256_set1_epi32(size_[0]), layer = _mm256_set1_epi32(size_[0] * size_[1]);
    const __m256i row0 = _mm256_mullo_epi32(i0[1], width), row1 = _mm256_mullo_epi32(i1[1], width);
    // Where every lane's i1 is i0 + 1 along s (all but the lanes at a wrap or a clamp), t00 and t10
    // lie side by side, likewise t01 and t11: one 8-byte gather element for the two.
    const bool adjacent =
        _mm256_movemask_epi8(_mm256_cmpeq_epi32(i1[0], _mm256_add_epi32(i0[0], _mm256_set1_epi32(1)))) == -1;
    auto plane = [&](__m256i k) {
      const __m256i base = _mm256_mullo_epi32(k, layer);
      const __m256i r0 = _mm256_add_epi32(base, row0), r1 = _mm256_add_epi32(base, row1);
      __m256 t00, t10, t01, t11;
      if (adjacent) {
        gatherPairs(texels_, _mm256_add_epi32(r0, i0[0]), t00, t10);
        gatherPairs(texels_, _mm256_add_epi32(r1, i0[0]), t01, t11);
      } else {
        t00 = _mm256_i32gather_ps(texels_, _mm256_add_epi32(r0, i0[0]), 4);
        t10 = _mm256_i32gather_ps(texels_, _mm256_add_epi32(r0, i1[0]), 4);
        t01 = _mm256_i32gather_ps(texels_, _mm256_add_epi32(r1, i0[0]), 4);
        t11 = _mm256_i32gather_ps(texels_, _mm256_add_epi32(r1, i1[0]), 4);
      }
      __m256 sum = _mm256_add_ps(_mm256_mul_ps(w00, t00), _mm256_mul_ps(w10, t10));
      sum = _mm256_add_ps(sum, _mm256_mul_ps(w01, t01));
      return _mm256_add_ps(sum, _mm256_mul_ps(w11, t11));
    };
    const __m256 ng = _mm256_sub_ps(one, g);
    out[0] = _mm256_add_ps(_mm256_mul_ps(ng, plane(i0[2])), _mm256_mul_ps(g, plane(i1[2])));
    auto constant = [&](__m256 c) {
      __m256 sum = _mm256_add_ps(_mm256_mul_ps(w00, c), _mm256_mul_ps(w10, c));
      sum = _mm256_add_ps(_mm256_add_ps(sum, _mm256_mul_ps(w01, c)), _mm256_mul_ps(w11, c));
      return _mm256_add_ps(_mm256_mul_ps(ng, sum), _mm256_mul_ps(g, sum));
    };
    out[1] = out[2] = constant(_mm256_setzero_ps());
    out[3] = constant(one);
  }
#endif

private:
  /// std::floor without a library call: exact for every float (|x| >= 2^23, inf and NaN are their
  /// own floor). Only -0 would come out +0, and u - 1/2 is never -0.
  static float floorExact(float x) {
    if (!(std::fabs(x) < 8388608.0F)) return x;
    const auto t = static_cast<float>(static_cast<int>(x));
    return t > x ? t - 1.0F : t;
  }
  int wrap(int a, int i) const {
    return repeatMask_[a] >= 0 ? (i & repeatMask_[a]) : std::min(std::max(i, 0), size_[a] - 1);
  }
#if defined(NPRT_BUILD_AVX2)
  /// Texels i and i + 1 of eight lanes: two gathers of four 8-byte pairs, split into the lanes'
  /// first and second texels (the same floats as two 4-byte gathers). GCC 12's avx2intrin.h
  /// passes _mm256_undefined_pd() as the gather's source, which -Wmaybe-uninitialized flags (a
  /// false positive; the masked form with a zero source measured slower).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
  [[gnu::always_inline]] static void gatherPairs(const float* texels, __m256i i, __m256& first, __m256& second) {
    const auto* pairs = reinterpret_cast<const double*>(texels);
    const __m256 lo = _mm256_castpd_ps(_mm256_i32gather_pd(pairs, _mm256_castsi256_si128(i), 4));
    const __m256 hi = _mm256_castpd_ps(_mm256_i32gather_pd(pairs, _mm256_extracti128_si256(i, 1), 4));
    detail::splitPairs(lo, hi, first, second);
  }
#pragma GCC diagnostic pop
  __m256i wrap8(int a, __m256i i) const {
    if (repeatMask_[a] >= 0) return _mm256_and_si256(i, _mm256_set1_epi32(repeatMask_[a]));
    return _mm256_min_epi32(_mm256_max_epi32(i, _mm256_setzero_si256()), _mm256_set1_epi32(size_[a] - 1));
  }
#endif

  const float* texels_ = nullptr;
  int size_[3] = {1, 1, 1};
  float sizeF_[3] = {1, 1, 1};
  int repeatMask_[3] = {0, 0, 0}; ///< size - 1 for REPEAT on a power of two, -1 for CLAMP_TO_EDGE
};

} // namespace NPRT_ISA
} // namespace nprt::raster
