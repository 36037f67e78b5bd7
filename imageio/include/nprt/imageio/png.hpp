#pragma once
// PNG encoding: the file framed by libpng, its image data deflated by zlib in strips at once, so
// that writing the everyday format loads no more than libpng and zlib (OpenImageIO, for every
// other format, is a plugin opened on demand: oiio_plugin.hpp) and takes a fraction of one core's
// time.

#include <cstddef>
#include <cstdint>
#include <string>

namespace nprt::imageio {

/// 8-bit RGBA (channels 4) or RGB (3) pixels as a PNG file's bytes. `first` is the top row,
/// `stride` the bytes from one row to the next below it (negative for a bottom-first buffer).
/// Every row is filtered Up (PNG spec 9.2; the first against a row of zeros, an image one row high
/// None), the
/// rows are deflated at zlib level 4 in strips of about 256 KiB, each strip primed with the 32 KiB
/// before it (pigz's scheme, so that a strip loses almost nothing against one stream), and there
/// is an oFFs chunk of (0, 0) pixels. The strips depend on the image's size only: the same bytes
/// for every thread count. Pixels are stored as given: alpha unassociated, as PNG defines it; or,
/// for RGBA pixels with `keepAlpha` false, as RGB (colour type 2) without their alpha.
std::string encodePng(int width, int height, int channels, const unsigned char* first, std::ptrdiff_t stride,
                      bool keepAlpha = true);
/// The same at 16 bits a sample (`first` and `stride` in samples, host order; the file stores them
/// big-endian, PNG spec 7.1).
std::string encodePng16(int width, int height, int channels, const std::uint16_t* first, std::ptrdiff_t stride,
                        bool keepAlpha = true);

} // namespace nprt::imageio
