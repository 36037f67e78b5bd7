#pragma once
// PNG encoding by libpng itself, so that writing the everyday format loads no more than libpng and
// zlib (OpenImageIO, for every other format, is a plugin opened on demand: oiio_plugin.hpp).

#include <cstddef>
#include <string>

namespace nprt::app {

/// 8-bit RGBA (channels 4) or RGB (3) pixels as a PNG file's bytes. `first` is the top row,
/// `stride` the bytes from one row to the next below it (negative for a bottom-first buffer).
/// The file is the one OpenImageIO 2.4 wrote for the same pixels (its PNG writer's settings:
/// zlib level 6, the default strategy, libpng's adaptive filters, an oFFs chunk of (0, 0) pixels),
/// so images and their hashes did not change when nprt stopped loading OpenImageIO for PNGs.
/// Pixels are stored as given: alpha unassociated, as PNG defines it.
std::string encodePng(int width, int height, int channels, const unsigned char* first, std::ptrdiff_t stride);

} // namespace nprt::app
