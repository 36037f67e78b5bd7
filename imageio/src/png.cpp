#include "nprt/imageio/png.hpp"

#include "nprt/core/error.hpp"
#include "nprt/core/parallel.hpp"

#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <csetjmp>
#include <cstdint>
#include <vector>

namespace nprt::imageio {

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

// One filter, Up, and zlib's run-length matcher (Z_RLE: matches at distance 1 only), chosen by
// measurement on 1080p renders of every style (bench/png_deflate.py): libpng's adaptive choice
// among the five filters per row was over half of the encoding; after Up, a render's flat regions
// are runs of zeros, which the run-length matcher takes at 2.2x the speed of level 4's lazy
// matcher for files 18% larger over the ten styles (level 1 was as fast, 22% larger).
constexpr int kLevel = 1;
constexpr int kStrategy = Z_RLE;
/// Filtered bytes a strip: small enough that a 1080p frame has dozens of strips for the threads,
/// large enough that the empty stored block closing each (5 bytes) and the restart of its
/// matcher cost nothing measurable.
constexpr std::size_t kStripBytes = std::size_t{1} << 18;
/// The rows [y0, y1) of the image filtered (PNG spec 7.3), written to `to` (rowBytes() each): each
/// its filter type byte and its bytes, all rows Up (the first against a row of zeros, as libpng
/// writes it, or None when it is the only row). With `dropAlpha` the rows are 8-bit RGBA and the
/// file's RGB: every fourth byte is left out as the rows are filtered, not in a copy before.
struct Rows {
  const unsigned char* first;
  std::ptrdiff_t stride;
  int height;
  std::size_t pixelBytes; ///< the file's bytes a row
  bool dropAlpha = false;

  std::size_t rowBytes() const { return pixelBytes + 1; }
  void filter(int y0, int y1, unsigned char* to) const {
    static constexpr unsigned char kZeros[4] = {};
    for (int y = y0; y < y1; ++y, to += rowBytes()) {
      const unsigned char* row = first + static_cast<std::ptrdiff_t>(y) * stride;
      to[0] = height == 1 ? 0 : 2;
      unsigned char* const bytes = to + 1;
      const unsigned char* above = y == 0 ? nullptr : row - stride;
      if (dropAlpha) {
        for (std::size_t i = 0, j = 0; i < pixelBytes; i += 3, j += 4) {
          const unsigned char* up = above ? above + j : kZeros;
          for (std::size_t c = 0; c < 3; ++c) bytes[i + c] = static_cast<unsigned char>(row[j + c] - up[c]);
        }
      } else if (!above) {
        std::copy_n(row, pixelBytes, bytes);
      } else {
        for (std::size_t i = 0; i < pixelBytes; ++i) bytes[i] = static_cast<unsigned char>(row[i] - above[i]);
      }
    }
  }
};

/// One strip's raw deflate and the Adler-32 of its filtered bytes.
struct Strip {
  std::string deflated;
  uLong adler = 0;
  std::size_t length = 0;
};

/// Rows [y0, y1) filtered and deflated raw, primed with the filtered byte before them (the only
/// one a run-length match reaches back to); `last` ends the stream (the final block), any other
/// strip ends on a byte boundary with an empty stored block (Z_SYNC_FLUSH), so that the strips'
/// outputs concatenate into one deflate stream. The filtered bytes and the output pass through the
/// thread's scratch, reused strip after strip: fresh pages cost more here than the filtering (the
/// kernel zeroes each one).
Strip deflateStrip(const Rows& rows, int y0, int y1, bool last) {
  thread_local std::vector<unsigned char> filtered, out;
  const int from = std::max(0, y0 - 1);
  const std::size_t total = static_cast<std::size_t>(y1 - from) * rows.rowBytes();
  // Grown, never shrunk nor cleared: resize zero-fills only what it adds.
  if (filtered.size() < total) filtered.resize(total);
  rows.filter(from, y1, filtered.data());
  const std::size_t length = static_cast<std::size_t>(y1 - y0) * rows.rowBytes();
  const unsigned char* data = filtered.data() + (total - length);
  z_stream z{};
  if (deflateInit2(&z, kLevel, Z_DEFLATED, -15, 8, kStrategy) != Z_OK)
    throw Error("cannot encode a PNG: zlib could not start");
  if (total > length) deflateSetDictionary(&z, data - 1, 1);
  if (const std::size_t bound = deflateBound(&z, static_cast<uLong>(length)) + 16; out.size() < bound)
    out.resize(bound);
  z.next_in = const_cast<Bytef*>(data);
  z.avail_in = static_cast<uInt>(length);
  z.next_out = out.data();
  z.avail_out = static_cast<uInt>(out.size());
  const int status = deflate(&z, last ? Z_FINISH : Z_SYNC_FLUSH);
  const std::size_t written = out.size() - z.avail_out;
  deflateEnd(&z);
  if (status != (last ? Z_STREAM_END : Z_OK) || z.avail_in != 0) throw Error("cannot encode a PNG: zlib failed");
  return {std::string(reinterpret_cast<const char*>(out.data()), written),
          adler32(adler32(0, nullptr, 0), data, static_cast<uInt>(length)), length};
}

/// The zlib stream (RFC 1950) of the filtered rows: a header, the strips, the Adler-32 of them all.
std::string zlibStream(const Rows& rows) {
  const int rowsPerStrip = static_cast<int>(std::max<std::size_t>(1, kStripBytes / rows.rowBytes()));
  const int strips = (rows.height + rowsPerStrip - 1) / rowsPerStrip;
  std::vector<Strip> parts(static_cast<std::size_t>(strips));
  parallel::forEach(0, strips, [&](int s) {
    parts[static_cast<std::size_t>(s)] =
        deflateStrip(rows, s * rowsPerStrip, std::min(rows.height, (s + 1) * rowsPerStrip), s + 1 == strips);
  });
  // CMF 0x78: deflate with a 32 KiB window; FLG 0x01: FLEVEL 0 (the fastest compressor), no
  // dictionary, and the check bits that make 0x7801 a multiple of 31.
  std::string z = "\x78\x01";
  uLong sum = adler32(0, nullptr, 0);
  for (const Strip& p : parts) {
    z += p.deflated;
    sum = adler32_combine(sum, p.adler, static_cast<z_off_t>(p.length));
  }
  for (int shift = 24; shift >= 0; shift -= 8) z += static_cast<char>((sum >> shift) & 0xFF);
  return z;
}
/// The PNG of rows already in the file's sample layout (`depth` bits a sample, bytes big-endian).
/// With `dropAlpha`, the rows are 8-bit RGBA and `channels` is the file's, 3.
std::string encodeRows(int width, int height, int channels, int depth, const unsigned char* first,
                       std::ptrdiff_t stride, bool dropAlpha = false) {
  const std::string idat = zlibStream(
      Rows{first, stride, height,
           static_cast<std::size_t>(width) * static_cast<std::size_t>(channels) * static_cast<std::size_t>(depth / 8),
           dropAlpha});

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
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), depth,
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
} // namespace

std::string encodePng(int width, int height, int channels, const unsigned char* first, std::ptrdiff_t stride,
                      bool keepAlpha) {
  const bool drop = channels == 4 && !keepAlpha;
  return encodeRows(width, height, drop ? 3 : channels, 8, first, stride, drop);
}

std::string encodePng16(int width, int height, int channels, const std::uint16_t* first, std::ptrdiff_t stride,
                        bool keepAlpha) {
  const int kept = channels == 4 && !keepAlpha ? 3 : channels;
  const std::size_t row = static_cast<std::size_t>(width) * static_cast<std::size_t>(kept);
  std::vector<unsigned char> bytes(2 * row * static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) {
    const std::uint16_t* in = first + static_cast<std::ptrdiff_t>(y) * stride;
    unsigned char* out = bytes.data() + 2 * row * static_cast<std::size_t>(y);
    for (std::size_t i = 0; i < row; ++i) {
      const std::uint16_t v = in[i / static_cast<std::size_t>(kept) * static_cast<std::size_t>(channels) +
                                 i % static_cast<std::size_t>(kept)];
      out[2 * i] = static_cast<unsigned char>(v >> 8), out[2 * i + 1] = static_cast<unsigned char>(v & 0xFF);
    }
  }
  return encodeRows(width, height, kept, 16, bytes.data(), static_cast<std::ptrdiff_t>(2 * row));
}

} // namespace nprt::imageio
