#include "nprt/shading/supersample.hpp"

#include "nprt/core/error.hpp"

#include <algorithm>
#include <array>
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
std::uint8_t encoded(double linear) {
  const double v = linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
  return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
}
} // namespace

raster::Framebuffer resolveSupersample(raster::Framebuffer s, int n) {
  if (n < 1 || s.width() % n != 0 || s.height() % n != 0)
    throw Error("resolveSupersample: a framebuffer of whole N x N blocks expected");
  if (n == 1) return s;
  const int w = s.width() / n, h = s.height() / n;
  raster::Framebuffer out(w, h, s.depthFormat());
  const auto& lin = linearOf();
  auto& colours = out.colours();
  auto& depth = out.depthStorage();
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
      raster::Rgba8& o = colours[out.index(x, y)];
      for (int k = 0; k < 3; ++k) o[k] = alpha > 0 ? encoded(rgb[k] / alpha) : 0;
      o[3] = static_cast<std::uint8_t>(std::lround(alpha / samples * 255.0));
      depth[out.index(x, y)] = nearest;
    }
  return out;
}

} // namespace nprt::shading
