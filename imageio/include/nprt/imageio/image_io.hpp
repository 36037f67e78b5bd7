#pragma once
// Image files, only here at the edge (ARCHITECTURE.md): PNG by libpng (png.hpp), every other format
// by OpenImageIO opened on demand (oiio_plugin.hpp); and every output file:
// written to a temporary name in the same folder, checked to the last byte and renamed, so that a
// failure (a full disk, a quota, an I/O error) never leaves a truncated file behind.

#include "nprt/raster/framebuffer.hpp"

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace nprt::imageio {

/// RGBA8 pixels, bottom row first (GL's order); flipped once here, to top row first.
void writeImage(const std::filesystem::path& path, int width, int height, const std::vector<raster::Rgba8>& pixels);

inline void writeImage(const std::filesystem::path& path, const raster::Framebuffer& fb) {
  writeImage(path, fb.width(), fb.height(), fb.colours());
}

/// RGBA16 pixels, bottom row first, as 16-bit PNG or through OpenImageIO (.tif, ...) as 16 bits.
void writeImage16(const std::filesystem::path& path, int width, int height, const std::vector<raster::Rgba16>& pixels);

/// The framebuffer's window depth (GL's depth buffer as float: 0 at the near plane, 1 at the far
/// plane and where nothing was drawn; D24 values k / (2^24 - 1)), top row first, as a one-channel
/// float image (channel Z) in the format `path` names (.exr, .tif): by OpenImageIO, written as
/// writeImage writes.
void writeDepth(const std::filesystem::path& path, const raster::Framebuffer& fb);

/// Whether writing `path` opens OpenImageIO (oiio_plugin.hpp): every format but PNG.
bool needsImagePlugin(const std::filesystem::path& path);

/// The image encoded in the format `path`'s extension names (nothing is written).
std::string encodeImage(const std::filesystem::path& path, int width, int height,
                        const std::vector<raster::Rgba8>& pixels);

/// Writes `text` to `path` atomically.
void writeText(const std::filesystem::path& path, const std::string& text);

/// Writes `bytes` to `path`: into a sibling temporary (`.NAME.tmpPID.EXT`), every write checked,
/// closed, fsync'ed, renamed over `path`, the folder synced. On any failure `path` keeps its old
/// content, the temporary is removed, and nprt::FileError says `<path>: cannot write: <reason>`.
/// Temporaries left by a killed earlier write to the same path are removed first.
void writeBytes(const std::filesystem::path& path, std::string_view bytes);

} // namespace nprt::imageio
