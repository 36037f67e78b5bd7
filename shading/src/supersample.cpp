#include "nprt/shading/supersample.hpp"

#include "nprt/core/error.hpp"
#include "nprt/core/parallel.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>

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

namespace {
/// resolveMultisampleInto's arithmetic over bytes [0, n) of the four samples' colours, into out
/// (which may be s0): straight-line, so that the compiler vectorises it.
void resolveBytes(const std::uint8_t* s0, const std::uint8_t* __restrict s1, const std::uint8_t* __restrict s2,
                  const std::uint8_t* __restrict s3, std::uint8_t* out, std::size_t n) {
  constexpr float kInv255 = 1.0F / 255.0F;
  for (std::size_t i = 0; i < n; ++i) {
    float sum = 0.0F + static_cast<float>(s0[i]) * kInv255;
    sum += static_cast<float>(s1[i]) * kInv255;
    sum += static_cast<float>(s2[i]) * kInv255;
    sum += static_cast<float>(s3[i]) * kInv255;
    // In [0, 1] without llvmpipe's clamp: float(255 * float(1/255)) is 1 exactly, so the mean
    // of four samples is at most 1 (a clamp's compare would keep the loop from vectorising).
    const float v = sum * 0.25F * (255.0F / 256.0F) + 32768.0F;
    out[i] = static_cast<std::uint8_t>(std::bit_cast<std::uint32_t>(v));
  }
}
} // namespace

void resolveMultisampleInto(raster::Framebuffer& first, std::span<const raster::Framebuffer> others) {
  for (const raster::Framebuffer& f : others)
    if (f.width() != first.width() || f.height() != first.height())
      throw Error("resolveMultisample: samples of one size expected");
  // llvmpipe resolves with util_blitter's resolve shader: the samples fetched as floats (unorm8
  // c as c * float(1/255): lp_build_unsigned_norm_to_float), summed in sample order from 0,
  // times 1/n, stored as unorm8 by lp_build_clamped_float_to_unsigned_norm: x * 255/256 added to
  // 2^15, whose float rounding (to nearest even) leaves round(x * 255) in the low 8 bits. Every
  // step in float, none fused (-ffp-contract=off). Measured: the rounding of ties in the mean
  // follows these float errors (0, 0, 217, 217 gives 109; 0, 0, 130, 0 gives 32).
  if (others.size() != 3) throw Error("resolveMultisample: 4 samples expected");
  auto bytesOf = [](const raster::Framebuffer& f) { return reinterpret_cast<const std::uint8_t*>(f.colours().data()); };
  const std::uint8_t *const s0 = bytesOf(first), *const s1 = bytesOf(others[0]), *const s2 = bytesOf(others[1]),
                            *const s3 = bytesOf(others[2]);
  auto* const out = reinterpret_cast<std::uint8_t*>(first.colours().data());
  const std::size_t bytes = first.colours().size() * 4;
  constexpr std::size_t kChunk = 1 << 14; // bytes a task
  parallel::forRange<std::size_t>(0, (bytes + kChunk - 1) / kChunk, 1, [&](parallel::Range<std::size_t> r) {
    const std::size_t at = r.begin() * kChunk, end = std::min(bytes, r.end() * kChunk);
    resolveBytes(s0 + at, s1 + at, s2 + at, s3 + at, out + at, end - at);
  });
}

void straightenAlpha(raster::Framebuffer& fb, int samples, const glm::vec4& background) {
  if (samples <= 1 || background != glm::vec4(0.0F)) return;
  for (raster::Rgba8& c : fb.colours()) {
    const unsigned a = c[3];
    if (a == 0 || a == 255) continue;
    for (std::size_t k = 0; k < 3; ++k) c[k] = static_cast<std::uint8_t>(std::min(255u, (c[k] * 255u + a / 2) / a));
  }
}

raster::Framebuffer resolveMultisample(const std::vector<raster::Framebuffer>& samples) {
  if (samples.empty()) throw Error("resolveMultisample: no samples");
  raster::Framebuffer out = samples.front();
  resolveMultisampleInto(out, std::span(samples).subspan(1));
  return out;
}

} // namespace nprt::shading
