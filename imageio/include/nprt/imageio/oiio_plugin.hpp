#pragma once
// OpenImageIO, as a plugin opened on demand. Debian's OpenImageIO brings about 260 shared
// libraries (OpenCV, FFmpeg, libheif, libjxl, GDCM, ...) whose loading and start-up cost a third
// of a second in every process that links it, for `nprt --help` as for a PNG render. So only
// libnprt_oiio.so (oiio_plugin.cpp) links it, and nprt opens it with dlopen the first time a
// command writes a format other than PNG (png.hpp) or draws text (the curvature legend, the
// study's montage); a command that does neither never loads it.

#include <cstddef>
#include <cstdint>
#include <string>

namespace nprt::imageio {

/// Text alignment about the anchor point, as OpenImageIO's ImageBufAlgo::render_text takes it.
enum class AlignX { Left, Right, Center };
enum class AlignY { Baseline, Top, Bottom, Center };

/// The plugin's functions. Images are 8-bit, `channels` per pixel, `first` the top row and
/// `stride` the bytes to the next row below (negative for nprt's bottom-first framebuffers).
/// Nothing throws across the boundary: failures return false with `error` set.
struct OiioPlugin {
  int abi; // kOiioPluginAbi: a plugin of another build is refused
  /// The image encoded in the format `path`'s extension names (nothing is written).
  bool (*encode)(const char* path, int width, int height, int channels, const unsigned char* first,
                 std::ptrdiff_t stride, std::string& out, std::string& error);
  /// The same for 16-bit pixels (`stride` in bytes).
  bool (*encode16)(const char* path, int width, int height, int channels, const std::uint16_t* first,
                   std::ptrdiff_t stride, std::string& out, std::string& error);
  /// The same for 32-bit float pixels (`stride` in bytes), a one-channel image named Z (a depth).
  bool (*encodeFloat)(const char* path, int width, int height, int channels, const float* first, std::ptrdiff_t stride,
                      std::string& out, std::string& error);
  /// `text` drawn in DejaVu Sans at `size` px, colour `rgb`, anchored at (x, y) (no font: nothing).
  void (*text)(unsigned char* first, std::ptrdiff_t stride, int width, int height, int channels, int x, int y,
               const char* text, int size, const float* rgb, AlignX ax, AlignY ay);
};

inline constexpr int kOiioPluginAbi = 3;

/// The resident memory the plugin adds once opened, with OpenImageIO and its libraries (127 MB
/// measured on Debian 12: `/usr/bin/time -f %M` of a 64x48 render to .exr against .png), rounded
/// up, for --max-memory's estimates.
inline constexpr std::uint64_t kOiioPluginBytes = 144ULL << 20;

/// The plugin, opened once per process (thread-safe); throws nprt::Error naming the library and
/// the reason when it cannot be opened (`what` says what needed it).
const OiioPlugin& oiioPlugin(const char* what);

} // namespace nprt::imageio
