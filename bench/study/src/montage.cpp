#include "nprt/study/montage.hpp"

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

} // namespace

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
