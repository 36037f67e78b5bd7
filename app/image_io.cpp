#include "image_io.hpp"

#include "nprt/preprocess/error.hpp"

#include <OpenImageIO/imageio.h>

#include <fstream>
#include <unistd.h>

namespace nprt::app {

namespace fs = std::filesystem;

namespace {
// A sibling temporary name that keeps the extension (OpenImageIO chooses the format by it).
fs::path temporaryFor(const fs::path& path) {
  fs::path tmp = path;
  std::string name = ".";
  name.append(path.stem().string()).append(".tmp").append(std::to_string(::getpid())).append(path.extension().string());
  tmp.replace_filename(name);
  return tmp;
}

void commit(const fs::path& tmp, const fs::path& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw FileError(path.string(), 0, std::string("cannot write: ").append(ec.message()));
  }
}
} // namespace

void writeImage(const fs::path& path, int width, int height, const std::vector<raster::Rgba8>& pixels) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  const fs::path tmp = temporaryFor(path);
  auto out = OIIO::ImageOutput::create(path.string());
  if (!out) throw FileError(path.string(), 0, "expected an image file name OpenImageIO can write (.png, .exr, ...)");
  const OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::UINT8);
  if (!out->open(tmp.string(), spec)) throw FileError(path.string(), 0, "cannot write: " + out->geterror());
  // Bottom row first in memory: start at the last row and step backwards.
  const auto stride = static_cast<OIIO::stride_t>(width) * 4;
  const auto* last =
      reinterpret_cast<const unsigned char*>(pixels.data()) + (static_cast<std::size_t>(height) - 1) * stride;
  const bool ok = out->write_image(OIIO::TypeDesc::UINT8, last, 4, -stride);
  out->close();
  if (!ok) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw FileError(path.string(), 0, "cannot write: " + out->geterror());
  }
  commit(tmp, path);
}

void writeText(const fs::path& path, const std::string& text) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  const fs::path tmp = temporaryFor(path);
  {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    if (!f) throw FileError(path.string(), 0, "cannot write");
  }
  commit(tmp, path);
}

} // namespace nprt::app
