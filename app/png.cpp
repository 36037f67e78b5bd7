#include "png.hpp"

#include "nprt/core/error.hpp"

#include <png.h>
#include <zlib.h>

#include <csetjmp>
#include <memory>

namespace nprt::app {

namespace {
struct Sink {
  std::string bytes;
  std::string error;
};

void append(png_structp png, png_bytep data, png_size_t n) {
  static_cast<Sink*>(png_get_io_ptr(png))->bytes.append(reinterpret_cast<const char*>(data), n);
}
void flush(png_structp) {}
void onError(png_structp png, png_const_charp message) {
  static_cast<Sink*>(png_get_error_ptr(png))->error = message;
  png_longjmp(png, 1);
}
void onWarning(png_structp, png_const_charp) {}
} // namespace

std::string encodePng(int width, int height, int channels, const unsigned char* first, std::ptrdiff_t stride) {
  Sink sink;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, onError, onWarning);
  if (!png) throw Error("cannot encode a PNG: out of memory");
  png_infop info = png_create_info_struct(png);
  // Every libpng call below may longjmp back here on an error: no C++ object with a destructor
  // is created between setjmp and the end of the encoding (sink outlives it).
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    throw Error("cannot encode a PNG: " + (sink.error.empty() ? std::string("out of memory") : sink.error));
  }
  png_set_write_fn(png, &sink, append, flush);
  // One filter, Up, at zlib level 4, chosen by measurement on 1080p renders of every style:
  // libpng's default adaptive choice among the five filters per row was over half of the
  // encoding, and levels 5-6 a tenth more, for files 2-7% smaller; levels 1-3 (zlib's fast
  // matcher) double the three-tone files.
  png_set_compression_level(png, 4);
  png_set_compression_strategy(png, Z_DEFAULT_STRATEGY);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               channels == 4 ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_oFFs(png, info, 0, 0, PNG_OFFSET_PIXEL);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y)
    png_write_row(png, const_cast<png_bytep>(first + static_cast<std::ptrdiff_t>(y) * stride));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return std::move(sink.bytes);
}

} // namespace nprt::app
