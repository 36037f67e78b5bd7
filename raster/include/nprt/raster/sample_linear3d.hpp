#pragma once
// LINEAR filtering of a 3D texture's first channel where each axis wraps by REPEAT on a
// power-of-two size or by CLAMP_TO_EDGE: the pencil style's hatch texture. The same formulas and
// the same float operations, in the same order, as sampleLevel (texture.cpp; GL 4.6 §8.14.2), so
// the same bits, specialised at set-up instead of per texel: REPEAT is a mask, the texels are
// floats already (Texture::redAsFloat), and the filter is written once over the lane type
// (lanes.hpp): one lane for sample(), eight with gathers in the AVX2 build (a texel and its
// neighbour along s as one 8-byte element where no lane wraps or clamps there).
//
// Per sample: u = size * s, i0 = wrap(floor(u - 1/2)), i1 = wrap(i0 + 1), alpha = frac(u - 1/2), the
// same for (j, beta) and (k, gamma); plane(k) = (1-a)(1-b) t00 + a(1-b) t10 + (1-a)b t01 + ab t11,
// summed left to right; result = (1-g) plane(k0) + g plane(k1). A non-finite coordinate takes
// texel 0 and a NaN weight, as sampleLevel's floorToInt does.

#include "nprt/raster/isa.hpp"
#include "nprt/raster/lanes.hpp"
#include "nprt/raster/texture.hpp"

#include <glm/vec3.hpp>

#include <cmath>
#include <cstdint>
#include <optional>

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
    float out[4];
    sample<Lanes<1>>(str.x, str.y, str.z, out);
    return {out[0], out[1], out[2], out[3]};
  }

#if defined(NPRT_BUILD_AVX2)
  /// Eight lanes, kept out of line: inlined three times, the pencil style's fragment stage grew too
  /// large to be inlined itself, and its pass 2 ran 4% slower.
  [[gnu::noinline]] void sample8(Lanes<8>::Float s, Lanes<8>::Float t, Lanes<8>::Float r,
                                 Lanes<8>::Float (&out)[4]) const {
    sample<Lanes<8>>(s, t, r, out);
  }
#endif

  /// W lanes at once (L: lanes.hpp), channel c of each lane into out[c].
  template <class L> [[gnu::always_inline]] void sample(typename L::Float s, typename L::Float t, typename L::Float r,
                                                        typename L::Float (&out)[4]) const {
    using F = typename L::Float;
    using I = typename L::Int;
    const F coord[3] = {s, t, r};
    I i0[3], i1[3];
    F f[3];
    for (int a = 0; a < 3; ++a) {
      const F us = coord[a] * F(sizeF_[a]) - F(0.5F);
      const F fl = L::floor(us);
      // floorToInt: non-finite -> 0, else the floor clamped to +-2^30.
      const F clamped = L::min(L::max(fl, F(-1073741824.0F)), F(1073741824.0F));
      const I n = L::truncToInt(clamped) & L::mask(L::abs(us) < F(INFINITY));
      f[a] = us - fl;
      i0[a] = wrap<L>(a, n);
      i1[a] = wrap<L>(a, n + I(1));
    }
    const F one(1.0F), a = f[0], b = f[1], g = f[2];
    const F na = one - a, nb = one - b;
    const F w00 = na * nb, w10 = a * nb, w01 = na * b, w11 = a * b;
    const I row0 = i0[1] * I(size_[0]), row1 = i1[1] * I(size_[0]);
    // Where every lane's i1 is i0 + 1 along s (all but the lanes at a wrap or a clamp), t00 and t10
    // lie side by side, likewise t01 and t11: fetched as pairs (one 8-byte gather element for two).
    const bool adjacent = L::all(i1[0] == i0[0] + I(1));
    auto plane = [&](I k) {
      const I base = k * I(size_[0] * size_[1]);
      const I r0 = base + row0, r1 = base + row1;
      F t00, t10, t01, t11;
      if (adjacent) {
        L::gatherPair(texels_, r0 + i0[0], t00, t10);
        L::gatherPair(texels_, r1 + i0[0], t01, t11);
      } else {
        t00 = L::gather(texels_, r0 + i0[0]), t10 = L::gather(texels_, r0 + i1[0]);
        t01 = L::gather(texels_, r1 + i0[0]), t11 = L::gather(texels_, r1 + i1[0]);
      }
      return ((w00 * t00 + w10 * t10) + w01 * t01) + w11 * t11;
    };
    const F ng = one - g;
    out[0] = ng * plane(i0[2]) + g * plane(i1[2]);
    auto constant = [&](F c) {
      const F sum = ((w00 * c + w10 * c) + w01 * c) + w11 * c;
      return ng * sum + g * sum;
    };
    out[1] = out[2] = constant(F(0.0F));
    out[3] = constant(one);
  }

private:
  template <class L> typename L::Int wrap(int a, typename L::Int i) const {
    using I = typename L::Int;
    if (repeatMask_[a] >= 0) return i & I(repeatMask_[a]);
    return L::min(L::max(i, I(0)), I(size_[a] - 1));
  }

  const float* texels_ = nullptr;
  int size_[3] = {1, 1, 1};
  float sizeF_[3] = {1, 1, 1};
  int repeatMask_[3] = {0, 0, 0}; ///< size - 1 for REPEAT on a power of two, -1 for CLAMP_TO_EDGE
};

} // namespace NPRT_ISA
} // namespace nprt::raster
