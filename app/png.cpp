#include "png.hpp"

#include "nprt/core/error.hpp"
#include "nprt/core/parallel.hpp"

#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <csetjmp>
#include <cstdint>
#include <vector>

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

// zlib level 4 and one filter, Up, chosen by measurement on 1080p renders of every style:
// libpng's default adaptive choice among the five filters per row was over half of the encoding,
// and levels 5-6 a tenth more, for files 2-7% smaller; levels 1-3 (zlib's fast matcher) double
// the three-tone files.
constexpr int kLevel = 4;
/// Filtered bytes a strip: small enough that a 1080p frame has dozens of strips for the threads,
/// large enough that the empty stored block closing each (5 bytes) and the restart of its
/// matcher cost nothing measurable.
constexpr std::size_t kStripBytes = std::size_t{1} << 18;
/// Deflate's window (RFC 1951): a strip may refer this far back into the strip before it.
constexpr std::size_t kWindow = 32768;

/// Raw deflate of data[begin, end), primed with the window before `begin`; `last` ends the stream
/// (the final block), any other strip ends on a byte boundary with an empty stored block
/// (Z_SYNC_FLUSH), so that the strips' outputs concatenate into one deflate stream.
std::string deflateStrip(const unsigned char* data, std::size_t begin, std::size_t end, bool last) {
  z_stream z{};
  if (deflateInit2(&z, kLevel, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw Error("cannot encode a PNG: zlib could not start");
  const std::size_t primed = std::min(begin, kWindow);
  if (primed > 0) deflateSetDictionary(&z, data + begin - primed, static_cast<uInt>(primed));
  std::string out(deflateBound(&z, static_cast<uLong>(end - begin)) + 16, '\0');
  z.next_in = const_cast<Bytef*>(data + begin);
  z.avail_in = static_cast<uInt>(end - begin);
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  const int status = deflate(&z, last ? Z_FINISH : Z_SYNC_FLUSH);
  const std::size_t written = out.size() - z.avail_out;
  deflateEnd(&z);
  if (status != (last ? Z_STREAM_END : Z_OK) || z.avail_in != 0) throw Error("cannot encode a PNG: zlib failed");
  out.resize(written);
  return out;
}

/// The zlib stream (RFC 1950) of the filtered rows: a header, the strips, the Adler-32 of them all.
std::string zlibStream(const std::vector<unsigned char>& raw, std::size_t rowBytes) {
  const std::size_t rowsPerStrip = std::max<std::size_t>(1, kStripBytes / rowBytes);
  const std::size_t rows = raw.size() / rowBytes, strips = (rows + rowsPerStrip - 1) / rowsPerStrip;
  std::vector<std::string> parts(strips);
  std::vector<uLong> adler(strips);
  parallel::forEach(std::size_t{0}, strips, [&](std::size_t s) {
    const std::size_t begin = s * rowsPerStrip * rowBytes, end = std::min(raw.size(), begin + rowsPerStrip * rowBytes);
    parts[s] = deflateStrip(raw.data(), begin, end, s + 1 == strips);
    adler[s] = adler32(adler32(0, nullptr, 0), raw.data() + begin, static_cast<uInt>(end - begin));
  });
  // CMF 0x78: deflate with a 32 KiB window; FLG 0x5E: level 2-5's FLEVEL 1, no dictionary, and
  // the check bits that make 0x785E a multiple of 31.
  std::string z = "\x78\x5E";
  uLong sum = adler32(0, nullptr, 0);
  for (std::size_t s = 0; s < strips; ++s) {
    z += parts[s];
    const std::size_t length = std::min(raw.size() - s * rowsPerStrip * rowBytes, rowsPerStrip * rowBytes);
    sum = adler32_combine(sum, adler[s], static_cast<z_off_t>(length));
  }
  for (int shift = 24; shift >= 0; shift -= 8) z += static_cast<char>((sum >> shift) & 0xFF);
  return z;
}
} // namespace

std::string encodePng(int width, int height, int channels, const unsigned char* first, std::ptrdiff_t stride) {
  // The filtered image (PNG spec 7.3): each row its filter type byte and its filtered bytes.
  const std::size_t pixelBytes = static_cast<std::size_t>(width) * channels, rowBytes = pixelBytes + 1;
  std::vector<unsigned char> raw(rowBytes * static_cast<std::size_t>(height));
  parallel::forRange<int>(0, height, 64, [&](const auto& r) {
    for (int y = r.begin(); y < r.end(); ++y) {
      unsigned char* out = raw.data() + static_cast<std::size_t>(y) * rowBytes;
      const unsigned char* row = first + static_cast<std::ptrdiff_t>(y) * stride;
      if (y == 0) { // Up against a row of zeros (as libpng writes it), or None for a single row
        out[0] = height == 1 ? 0 : 2;
        std::copy_n(row, pixelBytes, out + 1);
        continue;
      }
      const unsigned char* above = row - stride;
      out[0] = 2; // Up: each byte less the byte above it, modulo 256
      for (std::size_t i = 0; i < pixelBytes; ++i) out[1 + i] = static_cast<unsigned char>(row[i] - above[i]);
    }
  });
  const std::string idat = zlibStream(raw, rowBytes);

  Sink sink;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, onError, onWarning);
  if (!png) throw Error("cannot encode a PNG: out of memory");
  png_infop info = png_create_info_struct(png);
  // Every libpng call below may longjmp back here on an error: no C++ object with a destructor
  // is created between setjmp and the end of the encoding (sink and idat outlive it).
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    throw Error("cannot encode a PNG: " + (sink.error.empty() ? std::string("out of memory") : sink.error));
  }
  png_set_write_fn(png, &sink, append, flush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               channels == 4 ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_oFFs(png, info, 0, 0, PNG_OFFSET_PIXEL);
  png_write_info(png, info); // signature, IHDR, oFFs
  // The image data as IDAT chunks of at most 1 MiB (a chunk may hold up to 2^31 - 1 bytes; decoders
  // read them as one stream), then IEND, each framed (length, type, CRC) by libpng.
  constexpr std::size_t kChunk = std::size_t{1} << 20;
  for (std::size_t at = 0; at < idat.size(); at += kChunk)
    png_write_chunk(png, reinterpret_cast<png_const_bytep>("IDAT"), reinterpret_cast<png_const_bytep>(idat.data()) + at,
                    std::min(kChunk, idat.size() - at));
  png_write_chunk(png, reinterpret_cast<png_const_bytep>("IEND"), nullptr, 0);
  png_destroy_write_struct(&png, &info);
  return std::move(sink.bytes);
}

} // namespace nprt::app
