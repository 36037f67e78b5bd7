#include "legend.hpp"

#include "nprt/imageio/oiio_plugin.hpp"

#include <algorithm>
#include <cstdio>
#include <string>

namespace nprt::app {

namespace {
/// A float colour channel as OpenImageIO stores it in 8 bits (its convert_type: x 255, + 0.5,
/// truncated, clamped), so that the bar is the one ImageBufAlgo::fill drew.
unsigned char unorm(float c) { return static_cast<unsigned char>(std::clamp(c * 255.0F + 0.5F, 0.0F, 255.0F)); }

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%+.3g", v);
  return v == 0 ? "0" : b;
}

std::string title(shading::CurvatureQuantity q) {
  switch (q) {
  case shading::CurvatureQuantity::K1: return "k1";
  case shading::CurvatureQuantity::K2: return "k2";
  case shading::CurvatureQuantity::Mean: return "mean H";
  case shading::CurvatureQuantity::Gaussian: return "Gauss K";
  }
  return "";
}
} // namespace

std::vector<raster::Rgba8> withCurvatureLegend(const raster::Framebuffer& fb, const shading::Scene& s) {
  const int w = fb.width(), h = fb.height();
  std::vector<raster::Rgba8> out = fb.colours();
  const int barH = std::min(256, h * 3 / 5), barW = std::max(6, std::min(16, w / 40));
  const int text = std::clamp(h / 40, 9, 14);
  const int x0 = w - barW - 5 * text, y0 = (h - barH) / 2; // image coordinates, top left origin
  // No room: the bar and its labels take more than the right quarter (where the render, framed
  // in the middle, leaves paper), or the title does not fit above the bar. Left out rather than
  // drawn over the model (at 96 x 72 the labels' 9-pixel text took half the width).
  if (x0 < w * 3 / 4 || y0 < 2 * text || barH < 16) return out;
  // Image coordinates, top row first, over the bottom-first colours: the last row, stepping back.
  auto* first = reinterpret_cast<unsigned char*>(out.data() + fb.index(0, h - 1));
  const std::ptrdiff_t stride = -static_cast<std::ptrdiff_t>(w) * 4;
  auto set = [&](int x, int y, const unsigned char(&c)[4]) {
    if (x < 0 || y < 0 || x >= w || y >= h) return; // clipped, as ImageBufAlgo clips
    std::copy(c, c + 4, first + static_cast<std::ptrdiff_t>(y) * stride + static_cast<std::ptrdiff_t>(x) * 4);
  };
  for (int y = 0; y < barH; ++y) {
    const float x = 1.0F - 2.0F * (static_cast<float>(y) + 0.5F) / static_cast<float>(barH); // +1 at the top
    const glm::vec3 c = shading::divergingColour(x);
    const unsigned char colour[4] = {unorm(c.r), unorm(c.g), unorm(c.b), 255};
    for (int i = x0; i < x0 + barW; ++i) set(i, y0 + y, colour);
  }
  const unsigned char black8[4] = {0, 0, 0, 255}; // on the style's white background
  // The frame: the outline of the box with corners (x0 - 1, y0 - 1) and (x0 + barW, y0 + barH),
  // both included (ImageBufAlgo::render_box).
  for (int i = x0 - 1; i <= x0 + barW; ++i) {
    set(i, y0 - 1, black8);
    set(i, y0 + barH, black8);
  }
  for (int j = y0 - 1; j <= y0 + barH; ++j) {
    set(x0 - 1, j, black8);
    set(x0 + barW, j, black8);
  }
  const imageio::OiioPlugin& oiio = imageio::oiioPlugin("the curvature legend's text");
  const float black[3] = {0, 0, 0};
  auto label = [&](int x, int y, const std::string& t, imageio::AlignX ax, imageio::AlignY ay) {
    oiio.text(first, stride, w, h, 4, x, y, t.c_str(), text, black, ax, ay);
  };
  const int tx = x0 + barW + text / 2;
  const double r = s.curvatureRange;
  label(tx, y0, number(r), imageio::AlignX::Left, imageio::AlignY::Center);
  label(tx, y0 + barH / 2, "0", imageio::AlignX::Left, imageio::AlignY::Center);
  label(tx, y0 + barH, number(-r), imageio::AlignX::Left, imageio::AlignY::Center);
  label(x0 + barW / 2, y0 - text, title(s.curvatureQuantity), imageio::AlignX::Center, imageio::AlignY::Bottom);
  return out;
}

} // namespace nprt::app
