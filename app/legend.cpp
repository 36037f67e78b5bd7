#include "legend.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cstdio>
#include <string>

namespace nprt::app {

namespace {
namespace IBA = OIIO::ImageBufAlgo;
const char* kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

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
  if (x0 < 0 || barH < 16) return out;                     // no room: an image too small for a legend
  OIIO::ImageBuf img(OIIO::ImageSpec(w, h, 4, OIIO::TypeDesc::UINT8));
  // The framebuffer is bottom row first, the ImageBuf top row first: from the last row, stepping back.
  const OIIO::ROI all(0, w, 0, h, 0, 1, 0, 4);
  const auto stride = static_cast<OIIO::stride_t>(w) * 4;
  raster::Rgba8* last = out.data() + fb.index(0, h - 1);
  img.set_pixels(all, OIIO::TypeDesc::UINT8, last, 4, -stride);
  for (int y = 0; y < barH; ++y) {
    const float x = 1.0F - 2.0F * (static_cast<float>(y) + 0.5F) / static_cast<float>(barH); // +1 at the top
    const glm::vec3 c = shading::divergingColour(x);
    const float colour[4] = {c.r, c.g, c.b, 1.0F};
    IBA::fill(img, colour, OIIO::ROI(x0, x0 + barW, y0 + y, y0 + y + 1, 0, 1, 0, 4));
  }
  const float black[4] = {0, 0, 0, 1}; // on the style's white background
  IBA::render_box(img, x0 - 1, y0 - 1, x0 + barW, y0 + barH, black);
  const int tx = x0 + barW + text / 2;
  const double r = s.curvatureRange;
  IBA::render_text(img, tx, y0, number(r), text, kFont, black, IBA::TextAlignX::Left, IBA::TextAlignY::Center);
  IBA::render_text(img, tx, y0 + barH / 2, "0", text, kFont, black, IBA::TextAlignX::Left, IBA::TextAlignY::Center);
  IBA::render_text(img, tx, y0 + barH, number(-r), text, kFont, black, IBA::TextAlignX::Left, IBA::TextAlignY::Center);
  IBA::render_text(img, x0 + barW / 2, y0 - text, title(s.curvatureQuantity), text, kFont, black,
                   IBA::TextAlignX::Center, IBA::TextAlignY::Bottom);
  img.get_pixels(all, OIIO::TypeDesc::UINT8, last, 4, -stride);
  return out;
}

} // namespace nprt::app
