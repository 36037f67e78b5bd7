#pragma once
// textureLod() of an RGBA8 2D array texture with its mip chain, LINEAR magnification and
// LINEAR_MIPMAP_LINEAR minification, REPEAT on power-of-two sizes in s and t: the tonal art map.
// The same formulas and float operations, in the same order, as textureLod and sampleLevel
// (texture.cpp; GL 4.6 §8.14.2-8.14.3), so the same bits, specialised at set-up: REPEAT is a
// mask, the texels are gathered as 32-bit words (Texture::packedTexels), and the filter is written
// once over the lane type (lanes.hpp): one lane for sampleLod, eight in the AVX2 build.
//
// Per sample: lambda <= 0 (or NaN) magnifies: level 0; lambda >= q: level q; else levels
// d = floor(lambda) and d + 1 blended by f = lambda - d as (1 - f) a + f b, which for f = 0 is
// a exactly (1 a + 0 b, b finite), so a whole lambda costs one level. Within a level: layer =
// clamp(floor(r + 1/2), 0, layers - 1) (eq. 8.3), u = size s - 1/2, i0 = floor(u) & mask,
// i1 = (floor(u) + 1) & mask, alpha = u - floor(u), the same in t; the four texels weighted
// ((1-a)(1-b), a(1-b), (1-a)b, ab) and summed left to right, each channel texel / 255.

#include "nprt/raster/isa.hpp"
#include "nprt/raster/lanes.hpp"
#include "nprt/raster/texture.hpp"

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cmath>
#include <cstdint>
#include <optional>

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
    float out[4];
    sampleLod<Lanes<1>>(str.x, str.y, str.z, lambda, out);
    return {out[0], out[1], out[2], out[3]};
  }

  /// W lanes at once (L: lanes.hpp), channel c of each lane into out[c] (always inlined, as
  /// LinearSampler3D::sample).
  template <class L> [[gnu::always_inline]] void sampleLod(typename L::Float s, typename L::Float t,
                                                           typename L::Float r, typename L::Float lambda,
                                                           typename L::Float (&out)[4]) const {
    using F = typename L::Float;
    using I = typename L::Int;
    const F zero(0.0F), qf(static_cast<float>(q_));
    const auto minify = lambda > zero; // false for NaN
    const auto top = lambda >= qf;
    const F fl = L::floor(lambda);
    // d: 0 when magnifying, q at the top, else floor(lambda); f: 0 unless strictly between.
    const F d = L::select(L::select(zero, fl, minify), qf, top);
    const F f = L::select(zero, lambda - fl, minify && !top);
    const I di = L::truncToInt(d);
    level<L>(di, s, t, r, out);
    const auto blend = f != zero;
    if (!L::any(blend)) return;
    F b[4];
    level<L>(L::min(di + I(1), I(q_)), s, t, r, b);
    const F nf = F(1.0F) - f;
    for (int c = 0; c < 4; ++c) out[c] = L::select(out[c], nf * out[c] + f * b[c], blend);
  }

private:
  /// std::floor to int as sampleLevel's floorToInt: non-finite -> 0, else clamped to +-2^30;
  /// `floored` gets the floor itself.
  template <class L> static typename L::Int floorToInt(typename L::Float u, typename L::Float& floored) {
    using F = typename L::Float;
    floored = L::floor(u);
    const F clamped = L::min(L::max(floored, F(-1073741824.0F)), F(1073741824.0F));
    return L::truncToInt(clamped) & L::mask(L::abs(u) < F(INFINITY));
  }

  template <class L> void level(typename L::Int l, typename L::Float s, typename L::Float t, typename L::Float r,
                                typename L::Float (&out)[4]) const {
    using F = typename L::Float;
    using I = typename L::Int;
    const I w = L::gather(width_, l), h = L::gather(height_, l), base = L::gather(offset_, l);
    const I one(1), wm = w - one, hm = h - one;
    F ignored;
    const I layer = L::min(L::max(floorToInt<L>(r + F(0.5F), ignored), I(0)), I(layers_ - 1));
    const F us = s * L::toFloat(w) - F(0.5F), vs = t * L::toFloat(h) - F(0.5F);
    F fu, fv;
    const I i0 = floorToInt<L>(us, fu), j0 = floorToInt<L>(vs, fv);
    const F a = us - fu, b = vs - fv;
    const I plane = base + layer * (w * h);
    const I row0 = plane + (j0 & hm) * w, row1 = plane + ((j0 + one) & hm) * w;
    const I c0 = i0 & wm, c1 = (i0 + one) & wm;
    const auto* texels = reinterpret_cast<const std::int32_t*>(texels_);
    const I t00 = L::gather(texels, row0 + c0), t10 = L::gather(texels, row0 + c1);
    const I t01 = L::gather(texels, row1 + c0), t11 = L::gather(texels, row1 + c1);
    const F na = F(1.0F) - a, nb = F(1.0F) - b;
    const F w00 = na * nb, w10 = a * nb, w01 = na * b, w11 = a * b;
    for (int c = 0; c < 4; ++c) {
      auto ch = [&](I x) { return L::div255(L::toFloat(L::shiftRight(x, 8 * c) & I(255))); };
      out[c] = ((w00 * ch(t00) + w10 * ch(t10)) + w01 * ch(t01)) + w11 * ch(t11);
    }
  }

  const std::uint32_t* texels_ = nullptr;
  int q_ = 0, layers_ = 1;
  int width_[kMaxLevels] = {}, height_[kMaxLevels] = {}, offset_[kMaxLevels] = {};
};

} // namespace NPRT_ISA
} // namespace nprt::raster
