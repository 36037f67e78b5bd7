#include "nprt/study/montage.hpp"

#include "nprt/core/error.hpp"

#include "nprt/imageio/image_io.hpp"
#include "nprt/imageio/oiio_plugin.hpp"
#include "nprt/imageio/png.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace nprt::study {

namespace {
using nprt::imageio::AlignX;
using nprt::imageio::AlignY;
const float kBlack[3] = {0, 0, 0};
} // namespace

void writeMontage(const std::filesystem::path& path, const std::string& title, const std::vector<Tile>& tiles,
                  int columns) {
  if (tiles.empty()) return;
  const int tw = tiles[0].image->width(), th = tiles[0].image->height(), label = 30, head = 50;
  const int rows = (static_cast<int>(tiles.size()) + columns - 1) / columns;
  const int w = columns * tw, h = head + rows * (th + label);
  std::vector<unsigned char> img(static_cast<std::size_t>(w) * h * 3, 255); // white, top row first
  const nprt::imageio::OiioPlugin& oiio = nprt::imageio::oiioPlugin("the montage's labels");
  auto text = [&](int x, int y, const std::string& s, int size, AlignX ax) { // no font: no text, still a plot
    oiio.text(img.data(), static_cast<std::ptrdiff_t>(w) * 3, w, h, 3, x, y, s.c_str(), size, kBlack, ax,
              AlignY::Center);
  };
  text(w / 2, head / 2, title, 18, AlignX::Center);
  for (std::size_t k = 0; k < tiles.size(); ++k) {
    const raster::Framebuffer& fb = *tiles[k].image;
    const int x0 = static_cast<int>(k % columns) * tw, y0 = head + static_cast<int>(k / columns) * (th + label);
    text(x0 + tw / 2, y0 + label / 2, tiles[k].label, 15, AlignX::Center);
    for (int y = 0; y < std::min(th, fb.height()); ++y)
      for (int x = 0; x < std::min(tw, fb.width()); ++x) {
        const raster::Rgba8 p = fb.colours()[static_cast<std::size_t>(fb.height() - 1 - y) * fb.width() + x];
        std::copy(p.begin(), p.begin() + 3,
                  img.begin() + (static_cast<std::ptrdiff_t>(y0 + label + y) * w + x0 + x) * 3);
      }
  }
  nprt::imageio::writeBytes(path, nprt::imageio::encodePng(w, h, 3, img.data(), static_cast<std::ptrdiff_t>(w) * 3));
}

} // namespace nprt::study
