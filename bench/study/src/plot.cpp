#include "nprt/study/plot.hpp"

#include "nprt/core/error.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace nprt::study {

namespace {
namespace IBA = OIIO::ImageBufAlgo;
constexpr int kW = 900, kH = 600, kLeft = 110, kRight = 230, kTop = 60, kBottom = 80;
const char* kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
const float kBlack[3] = {0, 0, 0}, kGrey[3] = {0.85F, 0.85F, 0.85F};

void text(OIIO::ImageBuf& img, int x, int y, const std::string& s, int size,
          IBA::TextAlignX ax = IBA::TextAlignX::Left) {
  IBA::render_text(img, x, y, s, size, kFont, kBlack, ax, IBA::TextAlignY::Center); // no font: no text, still a plot
}

void save(OIIO::ImageBuf& img, const std::filesystem::path& path) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::filesystem::path tmp = path;
  std::string name = ".";
  name.append(path.stem().string()).append(".tmp").append(std::to_string(::getpid())).append(".png");
  tmp.replace_filename(name); // appended, not chained: GCC 12 warns falsely (-Wrestrict) on the chain
  if (!img.write(tmp.string()))
    throw FileError(path.string(), 0, std::string("cannot write the plot: ").append(img.geterror()));
  std::filesystem::rename(tmp, path);
}

std::string decade(int e) {
  char b[32];
  std::snprintf(b, sizeof b, "1e%d", e);
  return b;
}
} // namespace

void writeLogLogPlot(const std::filesystem::path& path, const std::string& title, const std::string& xLabel,
                     const std::string& yLabel, const std::vector<Series>& series) {
  double x0 = 1e300, x1 = 0, y0 = 1e300, y1 = 0;
  for (const Series& s : series)
    for (auto [x, y] : s.points)
      if (x > 0 && y > 0) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  if (!(x1 > 0)) return;
  const int ex0 = static_cast<int>(std::floor(std::log10(x0))), ex1 = static_cast<int>(std::ceil(std::log10(x1)));
  const int ey0 = static_cast<int>(std::floor(std::log10(y0))), ey1 = static_cast<int>(std::ceil(std::log10(y1)));
  const int pw = kW - kLeft - kRight, ph = kH - kTop - kBottom;
  auto px = [&](double x) { return kLeft + static_cast<int>(pw * (std::log10(x) - ex0) / std::max(1, ex1 - ex0)); };
  auto py = [&](double y) { return kTop + ph - static_cast<int>(ph * (std::log10(y) - ey0) / std::max(1, ey1 - ey0)); };
  OIIO::ImageBuf img(OIIO::ImageSpec(kW, kH, 3, OIIO::TypeDesc::UINT8));
  IBA::fill(img, {1.0F, 1.0F, 1.0F});
  for (int e = ex0; e <= ex1; ++e) {
    IBA::render_line(img, px(std::pow(10.0, e)), kTop, px(std::pow(10.0, e)), kTop + ph, kGrey);
    text(img, px(std::pow(10.0, e)), kTop + ph + 18, decade(e), 14, IBA::TextAlignX::Center);
  }
  for (int e = ey0; e <= ey1; ++e) {
    IBA::render_line(img, kLeft, py(std::pow(10.0, e)), kLeft + pw, py(std::pow(10.0, e)), kGrey);
    text(img, kLeft - 8, py(std::pow(10.0, e)), decade(e), 14, IBA::TextAlignX::Right);
  }
  IBA::render_box(img, kLeft, kTop, kLeft + pw, kTop + ph, kBlack);
  text(img, kW / 2, 28, title, 20, IBA::TextAlignX::Center);
  text(img, kLeft + pw / 2, kH - 30, xLabel, 16, IBA::TextAlignX::Center);
  text(img, 10, kTop - 20, yLabel, 16);
  int legendY = kTop + 10;
  for (const Series& s : series) {
    const float* c = s.colour.data();
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const int x = px(s.points[i].first), y = py(s.points[i].second);
      IBA::render_box(img, x - 3, y - 3, x + 3, y + 3, OIIO::cspan<float>(c, 3), true);
      if (i > 0)
        for (int d = -1; d <= 1; ++d)
          IBA::render_line(img, px(s.points[i - 1].first), py(s.points[i - 1].second) + d, x, y + d,
                           OIIO::cspan<float>(c, 3));
    }
    IBA::render_box(img, kW - kRight + 15, legendY - 5, kW - kRight + 35, legendY + 5, OIIO::cspan<float>(c, 3), true);
    text(img, kW - kRight + 42, legendY, s.name, 13);
    legendY += 22;
  }
  save(img, path);
}

void writeBarPlot(const std::filesystem::path& path, const std::string& title, const std::string& xLabel,
                  const std::vector<std::pair<std::string, double>>& bars, bool logarithmic) {
  double vmin = 1e300, vmax = 0;
  for (const auto& b : bars)
    if (b.second > 0) vmin = std::min(vmin, b.second), vmax = std::max(vmax, b.second);
  if (!(vmax > 0)) return;
  const int left = 300, pw = kW - left - 80, barH = 22, h = kTop + static_cast<int>(bars.size()) * (barH + 8) + 80;
  // Log axis: from the decade below the smallest value to the one above the largest.
  const int e0 = static_cast<int>(std::floor(std::log10(vmin))), e1 = static_cast<int>(std::ceil(std::log10(vmax)));
  auto length = [&](double v) {
    if (!(v > 0)) return 0;
    return logarithmic ? static_cast<int>(pw * (std::log10(v) - e0) / std::max(1, e1 - e0))
                       : static_cast<int>(pw * v / vmax);
  };
  OIIO::ImageBuf img(OIIO::ImageSpec(kW, h, 3, OIIO::TypeDesc::UINT8));
  IBA::fill(img, {1.0F, 1.0F, 1.0F});
  text(img, kW / 2, 28, title, 20, IBA::TextAlignX::Center);
  const int bottom = kTop + static_cast<int>(bars.size()) * (barH + 8);
  if (logarithmic)
    for (int e = e0; e <= e1; ++e) {
      const int x = left + length(std::pow(10.0, e));
      IBA::render_line(img, x, kTop - 5, x, bottom, kGrey);
      text(img, x, bottom + 14, decade(e), 13, IBA::TextAlignX::Center);
    }
  const float bar[3] = {0.25F, 0.45F, 0.75F};
  int y = kTop;
  for (const auto& [label, v] : bars) {
    IBA::render_box(img, left, y, left + length(v), y + barH, bar, true);
    text(img, left - 8, y + barH / 2, label, 13, IBA::TextAlignX::Right);
    char b[32];
    std::snprintf(b, sizeof b, v < 0.1 ? "%.3g" : "%.2f", v);
    text(img, left + length(v) + 6, y + barH / 2, b, 12);
    y += barH + 8;
  }
  text(img, left + pw / 2, h - 25, xLabel, 16, IBA::TextAlignX::Center);
  save(img, path);
}

void writeMontage(const std::filesystem::path& path, const std::string& title, const std::vector<Tile>& tiles,
                  int columns) {
  if (tiles.empty()) return;
  const int tw = tiles[0].image->width(), th = tiles[0].image->height(), label = 30, head = 50;
  const int rows = (static_cast<int>(tiles.size()) + columns - 1) / columns;
  const int w = columns * tw, h = head + rows * (th + label);
  OIIO::ImageBuf img(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::UINT8));
  IBA::fill(img, {1.0F, 1.0F, 1.0F});
  text(img, w / 2, head / 2, title, 18, IBA::TextAlignX::Center);
  for (std::size_t k = 0; k < tiles.size(); ++k) {
    const raster::Framebuffer& fb = *tiles[k].image;
    const int x0 = static_cast<int>(k % columns) * tw, y0 = head + static_cast<int>(k / columns) * (th + label);
    text(img, x0 + tw / 2, y0 + label / 2, tiles[k].label, 15, IBA::TextAlignX::Center);
    for (int y = 0; y < std::min(th, fb.height()); ++y)
      for (int x = 0; x < std::min(tw, fb.width()); ++x) {
        const raster::Rgba8 p = fb.colours()[static_cast<std::size_t>(fb.height() - 1 - y) * fb.width() + x];
        const float rgb[3] = {p[0] / 255.0F, p[1] / 255.0F, p[2] / 255.0F}; // the framebuffer is bottom row first
        img.setpixel(x0 + x, y0 + label + y, rgb, 3);
      }
  }
  save(img, path);
}

} // namespace nprt::study
