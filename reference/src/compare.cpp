#include "nprt/reference/compare.hpp"

#include "nprt/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace nprt::reference {

CompareMetrics compareImages(const raster::Framebuffer& a, const raster::Framebuffer& b,
                             std::vector<raster::Rgba8>* diff) {
  if (a.width() != b.width() || a.height() != b.height()) throw Error("compare: images of different sizes");
  if (!a.hasPrimitiveIds() || !b.hasPrimitiveIds()) throw Error("compare: both images need primitive ids");
  CompareMetrics m;
  m.width = a.width();
  m.height = a.height();
  m.pixels = static_cast<std::size_t>(m.width) * m.height;
  if (diff) diff->assign(m.pixels, {0, 0, 0, 255});
  double sq = 0;
  const auto& ca = a.colours();
  const auto& cb = b.colours();
  const auto& pa = a.primitiveIdStorage();
  const auto& pb = b.primitiveIdStorage();
  for (std::size_t i = 0; i < m.pixels; ++i) {
    const bool inA = pa[i] != raster::kNoPrimitive, inB = pb[i] != raster::kNoPrimitive;
    m.coveredA += inA;
    m.coveredB += inB;
    int d = 0;
    for (int c = 0; c < 4; ++c) {
      const int e = std::abs(int(ca[i][c]) - int(cb[i][c]));
      d = std::max(d, e);
      if (c < 3) sq += double(e) * e;
    }
    m.identicalPixels += d == 0;
    m.within1Pixels += d <= 1;
    m.within2Pixels += d <= 2;
    m.maxChannelDiff = std::max(m.maxChannelDiff, d);
    if (inA != inB) ++m.coverageMismatch;
    if (inA && inB) {
      m.primIdMismatch += pa[i] != pb[i];
      if (pa[i] == pb[i]) {
        const long steps = std::labs(static_cast<long>(a.depthStorage()[i]) - static_cast<long>(b.depthStorage()[i]));
        m.depthMismatch += steps > 2;
        m.depthMaxSteps = std::max(m.depthMaxSteps, steps);
      }
    }
    if (diff) {
      if (inA != inB)
        (*diff)[i] = {255, 0, 255, 255};
      else if (d > 0) {
        const float t = std::min(1.0F, static_cast<float>(d - 1) / 7.0F); // 1 -> blue, 8+ -> red
        (*diff)[i] = {static_cast<std::uint8_t>(255 * t), 0, static_cast<std::uint8_t>(255 * (1 - t)), 255};
      }
    }
  }
  const double mse = sq / (3.0 * static_cast<double>(m.pixels));
  m.psnrDb = mse > 0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : std::numeric_limits<double>::infinity();
  return m;
}

std::vector<raster::Rgba8> overlayImage(const raster::Framebuffer& a, const raster::Framebuffer& b,
                                        const std::vector<PixelMismatch>& mismatches) {
  std::vector<raster::Rgba8> out(a.colours().size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const raster::Rgba8 &p = a.colours()[i], &q = b.colours()[i];
    int d = 0;
    for (int c = 0; c < 4; ++c) d = std::max(d, std::abs(int(p[c]) - int(q[c])));
    // Over a white page: a transparent background counts as white.
    auto faded = [&](int c) {
      const double v = (p[c] * p[3] + 255.0 * (255 - p[3])) / 255.0;
      return static_cast<std::uint8_t>((v + 2.0 * 255.0) / 3.0 + 0.5);
    };
    if (d > 1)
      out[i] = {241, 0, 30, 255};
    else if (d == 1)
      out[i] = {255, 170, 0, 255};
    else
      out[i] = {faded(0), faded(1), faded(2), 255};
  }
  for (const PixelMismatch& m : mismatches) out[a.index(m.x, m.y)] = {241, 0, 30, 255};
  return out;
}

} // namespace nprt::reference
