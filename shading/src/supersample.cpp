#include "nprt/shading/supersample.hpp"

#include "nprt/core/error.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>

namespace nprt::shading {

namespace {
/// IEC 61966-2-1's decoding of an 8-bit value to linear light, exact in double.
const std::array<double, 256>& linearOf() {
  static const std::array<double, 256> table = [] {
    std::array<double, 256> t{};
    for (int k = 0; k < 256; ++k) {
      const double v = k / 255.0;
      t[static_cast<std::size_t>(k)] = v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
    }
    return t;
  }();
  return table;
}
/// IEC 61966-2-1's encoding of a linear value, in [0, 1].
double encodedUnit(double linear) {
  const double v = linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
  return std::clamp(v, 0.0, 1.0);
}

/// Each output pixel's box filter of its n x n samples, in linear light (alpha-weighted), as
/// `emit(index, rgb encoded in [0, 1], coverage in [0, 1], nearest depth bits)`.
template <class Emit> void resolveBlocks(const raster::Framebuffer& s, int n, const Emit& emit) {
  const int w = s.width() / n, h = s.height() / n;
  const auto& lin = linearOf();
  const double samples = static_cast<double>(n) * n;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double rgb[3] = {0, 0, 0}, alpha = 0;
      std::uint32_t nearest = s.depthBits(x * n, y * n);
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const raster::Rgba8& c = s.colour(x * n + i, y * n + j);
          const double a = c[3] / 255.0;
          for (int k = 0; k < 3; ++k) rgb[k] += a * lin[c[k]];
          alpha += a;
          nearest = std::min(nearest, s.depthBits(x * n + i, y * n + j));
        }
      double out[3];
      for (int k = 0; k < 3; ++k) out[k] = alpha > 0 ? encodedUnit(rgb[k] / alpha) : 0.0;
      emit(static_cast<std::size_t>(y) * w + x, out, alpha / samples, nearest);
    }
}
} // namespace

raster::Framebuffer resolveSupersample(raster::Framebuffer s, int n) {
  if (n < 1 || s.width() % n != 0 || s.height() % n != 0)
    throw Error("resolveSupersample: a framebuffer of whole N x N blocks expected");
  if (n == 1) return s;
  raster::Framebuffer out(s.width() / n, s.height() / n, s.depthFormat());
  auto& colours = out.colours();
  auto& depth = out.depthStorage();
  resolveBlocks(s, n, [&](std::size_t i, const double(&rgb)[3], double coverage, std::uint32_t nearest) {
    for (int k = 0; k < 3; ++k) colours[i][k] = static_cast<std::uint8_t>(std::lround(rgb[k] * 255.0));
    colours[i][3] = static_cast<std::uint8_t>(std::lround(coverage * 255.0));
    depth[i] = nearest;
  });
  return out;
}

std::vector<raster::Rgba16> resolveSupersample16(const raster::Framebuffer& s, int n) {
  if (n < 1 || s.width() % n != 0 || s.height() % n != 0)
    throw Error("resolveSupersample16: a framebuffer of whole N x N blocks expected");
  std::vector<raster::Rgba16> out(static_cast<std::size_t>(s.width() / n) * static_cast<std::size_t>(s.height() / n));
  if (n == 1) {
    for (std::size_t i = 0; i < out.size(); ++i)
      for (int k = 0; k < 4; ++k) out[i][k] = static_cast<std::uint16_t>(s.colours()[i][k] * 257);
    return out;
  }
  resolveBlocks(s, n, [&](std::size_t i, const double(&rgb)[3], double coverage, std::uint32_t) {
    for (int k = 0; k < 3; ++k) out[i][k] = static_cast<std::uint16_t>(std::lround(rgb[k] * 65535.0));
    out[i][3] = static_cast<std::uint16_t>(std::lround(coverage * 65535.0));
  });
  return out;
}

raster::Framebuffer resolveMultisample(const std::vector<raster::Framebuffer>& samples) {
  if (samples.empty()) throw Error("resolveMultisample: no samples");
  const raster::Framebuffer& first = samples.front();
  for (const raster::Framebuffer& f : samples)
    if (f.width() != first.width() || f.height() != first.height())
      throw Error("resolveMultisample: samples of one size expected");
  raster::Framebuffer out = first;
  auto& colours = out.colours();
  // llvmpipe resolves with util_blitter's resolve shader: the samples fetched as floats (unorm8
  // c as c * float(1/255): lp_build_unsigned_norm_to_float), summed in sample order from 0,
  // times 1/n, stored as unorm8 by lp_build_clamped_float_to_unsigned_norm: x * 255/256 added to
  // 2^15, whose float rounding (to nearest even) leaves round(x * 255) in the low 8 bits. Every
  // step in float, none fused (-ffp-contract=off). Measured: the rounding of ties in the mean
  // follows these float errors (0, 0, 217, 217 gives 109; 0, 0, 130, 0 gives 32).
  const float inv255 = 1.0F / 255.0F, invN = 1.0F / static_cast<float>(samples.size());
  for (std::size_t i = 0; i < colours.size(); ++i)
    for (std::size_t k = 0; k < 4; ++k) {
      float sum = 0.0F;
      for (const raster::Framebuffer& f : samples) sum += static_cast<float>(f.colours()[i][k]) * inv255;
      const float v = std::clamp(sum * invN, 0.0F, 1.0F) * (255.0F / 256.0F) + 32768.0F;
      colours[i][k] = static_cast<std::uint8_t>(std::bit_cast<std::uint32_t>(v) & 0xFFu);
    }
  return out;
}

} // namespace nprt::shading
