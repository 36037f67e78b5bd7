#include "nprt/raster/texture.hpp"

#include "nprt/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace nprt::raster {

Texture::Texture(TextureTarget target, TextureFormat format, int width, int height, int depth,
                 std::vector<std::uint8_t> texels)
    : target_(target), format_(format) {
  if (target == TextureTarget::Tex2D) depth = 1;
  if (width < 1 || height < 1 || depth < 1 ||
      texels.size() != static_cast<std::size_t>(width) * height * depth * channels())
    throw Error("texture size does not match its texels");
  levels_.push_back({width, height, depth, std::move(texels)});
}

Texture::Texture(TextureTarget target, TextureFormat format, std::vector<TextureLevel> levels)
    : target_(target), format_(format), levels_(std::move(levels)) {
  if (target == TextureTarget::Tex3D || levels_.empty()) throw Error("a mipmapped texture is 2D or a 2D array");
  for (std::size_t i = 0; i < levels_.size(); ++i) {
    const TextureLevel& l = levels_[i];
    const TextureLevel* up = i ? &levels_[i - 1] : nullptr;
    const bool size =
        up ? l.width == std::max(1, up->width / 2) && l.height == std::max(1, up->height / 2) && l.depth == up->depth
           : l.width >= 1 && l.height >= 1 && l.depth >= 1;
    if (!size || l.texels.size() != static_cast<std::size_t>(l.width) * l.height * l.depth * channels())
      throw Error("texture level " + std::to_string(i) + " does not halve the level above it");
  }
  if (levels_.back().width != 1 || levels_.back().height != 1) throw Error("a mipmap chain ends at 1 x 1");
}

void Texture::generateMipmaps() {
  if (target_ == TextureTarget::Tex3D) return;
  const int c = channels();
  while (levels_.back().width > 1 || levels_.back().height > 1) {
    const TextureLevel& src = levels_.back();
    TextureLevel dst{std::max(1, src.width / 2), std::max(1, src.height / 2), src.depth, {}};
    dst.texels.resize(static_cast<std::size_t>(dst.width) * dst.height * dst.depth * c);
    for (int z = 0; z < dst.depth; ++z)
      for (int y = 0; y < dst.height; ++y)
        for (int x = 0; x < dst.width; ++x)
          for (int ch = 0; ch < c; ++ch) {
            int sum = 0, n = 0;
            for (int dy = 0; dy < 2; ++dy)
              for (int dx = 0; dx < 2; ++dx) {
                const int sx = std::min(2 * x + dx, src.width - 1), sy = std::min(2 * y + dy, src.height - 1);
                sum += src.texels[((static_cast<std::size_t>(z) * src.height + sy) * src.width + sx) * c + ch];
                ++n;
              }
            dst.texels[((static_cast<std::size_t>(z) * dst.height + y) * dst.width + x) * c + ch] =
                static_cast<std::uint8_t>((sum + n / 2) / n);
          }
    levels_.push_back(std::move(dst));
  }
}

glm::vec4 Texture::fetch(int level, int i, int j, int k) const {
  const TextureLevel& l = levels_[static_cast<std::size_t>(level)];
  const std::uint8_t* p = &l.texels[((static_cast<std::size_t>(k) * l.height + j) * l.width + i) * channels()];
  if (format_ == TextureFormat::R8) return {p[0] / 255.0F, 0.0F, 0.0F, 1.0F};
  return {p[0] / 255.0F, p[1] / 255.0F, p[2] / 255.0F, p[3] / 255.0F};
}

const std::vector<float>& Texture::redAsFloat() const {
  std::call_once(red_->once, [this] {
    const TextureLevel& l = levels_[0];
    const std::size_t n = static_cast<std::size_t>(l.width) * l.height * l.depth;
    const auto c = static_cast<std::size_t>(channels());
    red_->red.resize(n);
    for (std::size_t i = 0; i < n; ++i) red_->red[i] = l.texels[i * c] / 255.0F; // as fetch() divides
  });
  return red_->red;
}

const Texture::PackedCache& Texture::packed() const {
  std::call_once(packed_->once, [this] {
    if (format_ != TextureFormat::RGBA8) throw Error("packed texels are RGBA8");
    for (const TextureLevel& l : levels_) {
      packed_->offsets.push_back(packed_->texels.size());
      const std::size_t n = l.texels.size() / 4;
      packed_->texels.resize(packed_->texels.size() + n);
      std::memcpy(packed_->texels.data() + packed_->offsets.back(), l.texels.data(), 4 * n);
    }
  });
  return *packed_;
}

const std::vector<std::uint32_t>& Texture::packedTexels() const { return packed().texels; }
const std::vector<std::size_t>& Texture::levelOffsets() const { return packed().offsets; }

int wrapCoord(Wrap w, int i, int size) {
  auto tmod = [](int a, int b) { return a - b * static_cast<int>(std::floor(static_cast<double>(a) / b)); };
  switch (w) {
  case Wrap::Repeat: return tmod(i, size);
  case Wrap::ClampToEdge: return std::clamp(i, 0, size - 1);
  case Wrap::MirroredRepeat: {
    const int a = tmod(i, 2 * size) - size;
    const int mirror = a >= 0 ? a : -(1 + a);
    return (size - 1) - mirror;
  }
  }
  return 0;
}

namespace {
// Keeps floor() of huge or non-finite coordinates inside int range; wrapping makes the exact
// integer irrelevant past 2^24 (a float has no fractional bits there).
int floorToInt(float u) {
  if (!std::isfinite(u)) return 0;
  return static_cast<int>(std::clamp(std::floor(u), -1073741824.0F, 1073741824.0F));
}
} // namespace

glm::vec4 sampleLevel(const Texture& tex, const Sampler& smp, int level, bool linear, glm::vec3 str) {
  const TextureLevel& l = tex.level(level);
  const bool is3D = tex.target() == TextureTarget::Tex3D;
  int layer = 0;
  if (tex.target() == TextureTarget::Tex2DArray)
    layer = std::clamp(floorToInt(str.z + 0.5F), 0, l.depth - 1); // GL 4.6 eq. 8.3
  const float u = str.x * static_cast<float>(l.width), v = str.y * static_cast<float>(l.height);
  const float w = str.z * static_cast<float>(l.depth);
  if (!linear) {
    const int i = wrapCoord(smp.wrapS, floorToInt(u), l.width), j = wrapCoord(smp.wrapT, floorToInt(v), l.height);
    const int k = is3D ? wrapCoord(smp.wrapR, floorToInt(w), l.depth) : layer;
    return tex.fetch(level, i, j, k);
  }
  const float us = u - 0.5F, vs = v - 0.5F, ws = w - 0.5F;
  const int i0r = floorToInt(us), j0r = floorToInt(vs), k0r = floorToInt(ws);
  const float alpha = us - std::floor(us), beta = vs - std::floor(vs), gamma = ws - std::floor(ws);
  const int i0 = wrapCoord(smp.wrapS, i0r, l.width), i1 = wrapCoord(smp.wrapS, i0r + 1, l.width);
  const int j0 = wrapCoord(smp.wrapT, j0r, l.height), j1 = wrapCoord(smp.wrapT, j0r + 1, l.height);
  auto plane = [&](int k) {
    return (1 - alpha) * (1 - beta) * tex.fetch(level, i0, j0, k) + alpha * (1 - beta) * tex.fetch(level, i1, j0, k) +
           (1 - alpha) * beta * tex.fetch(level, i0, j1, k) + alpha * beta * tex.fetch(level, i1, j1, k);
  };
  if (!is3D) return plane(layer);
  const int k0 = wrapCoord(smp.wrapR, k0r, l.depth), k1 = wrapCoord(smp.wrapR, k0r + 1, l.depth);
  return (1 - gamma) * plane(k0) + gamma * plane(k1);
}

float textureLambda(const Texture& tex, glm::vec3 dPdx, glm::vec3 dPdy) {
  const TextureLevel& l = tex.level(0);
  const glm::vec3 size(static_cast<float>(l.width), static_cast<float>(l.height),
                       tex.target() == TextureTarget::Tex3D ? static_cast<float>(l.depth) : 0.0F);
  const glm::vec3 dx = dPdx * size, dy = dPdy * size;
  const float rho =
      std::max(std::sqrt(dx.x * dx.x + dx.y * dx.y + dx.z * dx.z), std::sqrt(dy.x * dy.x + dy.y * dy.y + dy.z * dy.z));
  return std::log2(rho); // -inf for rho = 0: magnification
}

glm::vec4 textureLod(const Texture& tex, const Sampler& smp, glm::vec3 str, float lambda) {
  // GL 4.6 §8.14: c = 0.5 when the magnification filter is LINEAR and the minification filter
  // NEAREST_MIPMAP_NEAREST or NEAREST_MIPMAP_LINEAR, else 0; lambda > c minifies.
  const bool nearestMip = smp.minFilter == Filter::NearestMipmapNearest || smp.minFilter == Filter::NearestMipmapLinear;
  const float c = smp.magFilter == Filter::Linear && nearestMip ? 0.5F : 0.0F;
  if (!(lambda > c)) return sampleLevel(tex, smp, 0, smp.magFilter == Filter::Linear, str);
  const int q = tex.levelCount() - 1;
  switch (smp.minFilter) {
  case Filter::Nearest: return sampleLevel(tex, smp, 0, false, str);
  case Filter::Linear: return sampleLevel(tex, smp, 0, true, str);
  case Filter::NearestMipmapNearest:
  case Filter::LinearMipmapNearest: {
    // d = ceil(lambda + 1/2) - 1 for lambda > 1/2, else 0 (GL 4.6 eq. 8.16), clamped to q.
    const int d = lambda <= 0.5F ? 0 : std::min(q, static_cast<int>(std::ceil(std::min(lambda, 1e6F) + 0.5F)) - 1);
    return sampleLevel(tex, smp, d, smp.minFilter == Filter::LinearMipmapNearest, str);
  }
  case Filter::NearestMipmapLinear:
  case Filter::LinearMipmapLinear: {
    const bool lin = smp.minFilter == Filter::LinearMipmapLinear;
    if (lambda >= static_cast<float>(q)) return sampleLevel(tex, smp, q, lin, str);
    const int d1 = static_cast<int>(std::floor(lambda)), d2 = d1 + 1;
    const float f = lambda - std::floor(lambda);
    return (1 - f) * sampleLevel(tex, smp, d1, lin, str) + f * sampleLevel(tex, smp, d2, lin, str);
  }
  }
  return {};
}

} // namespace nprt::raster
