// libnprt_oiio.so: the only code of nprt that links OpenImageIO (oiio_plugin.hpp).

#include "nprt/imageio/oiio_plugin.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <cstring>
#include <vector>

namespace {
using nprt::imageio::AlignX;
using nprt::imageio::AlignY;

const char* kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/// OpenImageIO and OpenEXR on the calling thread alone: nprt's images are one or a few at a time,
/// and thread pools left running at exit made LeakSanitizer fail now and then ("encountered a
/// fatal error") in the sanitizer build. -1: OpenEXR's pool off.
void singleThreaded() {
  static const bool set = [] {
    OIIO::attribute("threads", 1);
    OIIO::attribute("exr_threads", -1);
    return true;
  }();
  (void)set;
}

/// One encoder for both pixel types: `type` is what `first` holds and what the file stores.
bool encodeAs(const char* path, int width, int height, int channels, OIIO::TypeDesc type, const void* first,
              std::ptrdiff_t stride, std::string& out, std::string& error) {
  singleThreaded();
  auto o = OIIO::ImageOutput::create(path);
  if (!o) {
    error = "expected an image file name OpenImageIO can write (.png, .exr, .tif, ...)";
    return false;
  }
  if (!o->supports("ioproxy")) {
    error = "expected an image format that can be encoded in memory (.png, .exr, .tif, ...)";
    return false;
  }
  std::vector<unsigned char> encoded;
  OIIO::Filesystem::IOVecOutput memory(encoded);
  OIIO::ImageSpec spec(width, height, channels, type);
  if (channels == 1 && type == OIIO::TypeDesc::FLOAT) spec.channelnames = {"Z"};
  o->set_ioproxy(&memory);
  if (!o->open(path, spec)) {
    error = "cannot encode: " + o->geterror();
    return false;
  }
  const bool written = o->write_image(type, first, static_cast<OIIO::stride_t>(channels * type.size()), stride);
  if (!o->close() || !written) {
    error = "cannot encode: " + o->geterror();
    return false;
  }
  out.assign(reinterpret_cast<const char*>(encoded.data()), encoded.size());
  return true;
}

bool encode(const char* path, int width, int height, int channels, const unsigned char* first, std::ptrdiff_t stride,
            std::string& out, std::string& error) {
  return encodeAs(path, width, height, channels, OIIO::TypeDesc::UINT8, first, stride, out, error);
}

bool encode16(const char* path, int width, int height, int channels, const std::uint16_t* first, std::ptrdiff_t stride,
              std::string& out, std::string& error) {
  return encodeAs(path, width, height, channels, OIIO::TypeDesc::UINT16, first, stride, out, error);
}

bool encodeFloat(const char* path, int width, int height, int channels, const float* first, std::ptrdiff_t stride,
                 std::string& out, std::string& error) {
  return encodeAs(path, width, height, channels, OIIO::TypeDesc::FLOAT, first, stride, out, error);
}

void text(unsigned char* first, std::ptrdiff_t stride, int width, int height, int channels, int x, int y, const char* s,
          int size, const float* rgb, AlignX ax, AlignY ay) {
  singleThreaded();
  // Drawn on a copy of the image (render_text blends into what is there) and copied back. The copy
  // has a margin wider than the text on every side: OpenImageIO 2.4's render_text aborts (an
  // assertion in its pixel iterator) on text that runs off the image, as a curvature legend's
  // title does on a 96 x 72 render; the text's pixels off the image are then dropped.
  const int margin = size * (static_cast<int>(std::strlen(s)) + 2);
  OIIO::ImageBuf img(OIIO::ImageSpec(width + 2 * margin, height + 2 * margin, channels, OIIO::TypeDesc::UINT8));
  OIIO::ImageBufAlgo::zero(img);
  const OIIO::ROI inside(margin, margin + width, margin, margin + height, 0, 1, 0, channels);
  img.set_pixels(inside, OIIO::TypeDesc::UINT8, first, channels, stride);
  const float colour[4] = {rgb[0], rgb[1], rgb[2], 1.0F};
  OIIO::ImageBufAlgo::render_text(img, x + margin, y + margin, s, size, kFont, OIIO::cspan<float>(colour, channels),
                                  static_cast<OIIO::ImageBufAlgo::TextAlignX>(ax),
                                  static_cast<OIIO::ImageBufAlgo::TextAlignY>(ay));
  img.get_pixels(inside, OIIO::TypeDesc::UINT8, first, channels, stride);
}

const nprt::imageio::OiioPlugin kPlugin{nprt::imageio::kOiioPluginAbi, encode, encode16, encodeFloat, text};
} // namespace

extern "C" __attribute__((visibility("default"))) const nprt::imageio::OiioPlugin* nprt_oiio_plugin() {
  return &kPlugin;
}
