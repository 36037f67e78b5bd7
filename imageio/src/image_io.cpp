#include "nprt/imageio/image_io.hpp"

#include "nprt/core/error.hpp"
#include "nprt/core/stages.hpp"

#include "nprt/imageio/oiio_plugin.hpp"
#include "nprt/imageio/png.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <limits>
#include <optional>
#include <sys/stat.h>
#include <unistd.h>

namespace nprt::imageio {

namespace fs = std::filesystem;

namespace {
// A sibling temporary name that keeps the extension (OpenImageIO chooses the format by it):
// `.NAME.tmpPID.EXT`, so that a killed run's leftovers can be told by name and removed (below).
fs::path temporaryFor(const fs::path& path) {
  fs::path tmp = path;
  std::string name = ".";
  name.append(path.stem().string()).append(".tmp").append(std::to_string(::getpid())).append(path.extension().string());
  tmp.replace_filename(name);
  return tmp;
}

[[noreturn]] void fail(const fs::path& path, const std::string& what) { throw FileError(path.string(), 0, what); }

std::string reason(int err) { return std::strerror(err); }

/// The folder exists (made if need be) and `path` is not itself a folder; stale temporaries of a
/// killed earlier write to the same path (their process no longer runs) are removed.
void prepare(const fs::path& path) {
  std::error_code ec;
  if (path.has_parent_path()) {
    fs::create_directories(path.parent_path(), ec);
    if (ec) fail(path, "cannot create the folder " + path.parent_path().string() + ": " + ec.message());
  }
  if (fs::is_directory(path, ec)) fail(path, "cannot write: it is a folder");
  std::string prefix = "."; // appended, not chained with +: GCC 12 warns falsely (-Wrestrict) on the chain
  prefix.append(path.stem().string()).append(".tmp");
  const std::string ext = path.extension().string();
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (n.size() <= prefix.size() + ext.size() || n.compare(0, prefix.size(), prefix) != 0 ||
        n.compare(n.size() - ext.size(), ext.size(), ext) != 0)
      continue;
    const std::string pid = n.substr(prefix.size(), n.size() - prefix.size() - ext.size());
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos || pid.size() > 9) continue;
    const pid_t p = static_cast<pid_t>(std::stol(pid));
    if (p != ::getpid() && ::kill(p, 0) != 0 && errno == ESRCH) fs::remove(it->path(), ec);
  }
}

/// fsync of a file or folder by name; false (errno set) on failure.
bool syncPath(const fs::path& p, bool directory) {
  const int fd = ::open(p.c_str(), (directory ? O_RDONLY | O_DIRECTORY : O_RDONLY) | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  const int saved = errno;
  ::close(fd);
  errno = saved;
  return ok;
}

/// The temporary is complete: flushed to the disk, renamed over `path`, the rename itself synced.
/// On any failure the temporary is removed and the previous `path` is untouched.
void commit(const fs::path& tmp, const fs::path& path) {
  std::error_code ec;
  if (!syncPath(tmp, false)) {
    const int err = errno;
    fs::remove(tmp, ec);
    fail(path, "cannot write: " + reason(err));
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    fail(path, "cannot write: " + ec.message());
  }
  (void)syncPath(path.has_parent_path() ? path.parent_path() : fs::path("."), true); // best effort: the rename
}
} // namespace

void writeImage(const fs::path& path, int width, int height, const std::vector<raster::Rgba8>& pixels) {
  // Encoded in memory, then written by writeBytes: an image library's own file writes need not
  // report a failed write (OpenImageIO's PNG writer committed a 64 KiB truncated file on a full
  // disk, with success), ours check every byte.
  Stage stage("encode");
  const std::string encoded = encodeImage(path, width, height, pixels);
  stage.next("write");
  writeBytes(path, encoded);
}

namespace {
bool isPng(const fs::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".png";
}
} // namespace

bool needsImagePlugin(const fs::path& path) { return !isPng(path); }

namespace {
/// Whether every pixel's alpha is full: such an image is written to PNG as RGB (a quarter less to
/// deflate, and a smaller file), which every reader gives back with alpha full.
template <class Pixel> bool opaque(const std::vector<Pixel>& pixels) {
  constexpr auto full = std::numeric_limits<typename Pixel::value_type>::max();
  return std::all_of(pixels.begin(), pixels.end(), [](const Pixel& p) { return p[3] == full; });
}
} // namespace

std::string encodeImage(const fs::path& path, int width, int height, const std::vector<raster::Rgba8>& pixels) {
  // Bottom row first in memory: start at the last row and step backwards.
  const auto stride = static_cast<std::ptrdiff_t>(width) * 4;
  const auto* last =
      reinterpret_cast<const unsigned char*>(pixels.data()) + (static_cast<std::size_t>(height) - 1) * stride;
  if (isPng(path)) return encodePng(width, height, 4, last, -stride, !opaque(pixels));
  std::string out, error;
  if (!oiioPlugin(("writing " + path.filename().string()).c_str())
           .encode(path.c_str(), width, height, 4, last, -stride, out, error))
    fail(path, error);
  return out;
}

void writeImage16(const fs::path& path, int width, int height, const std::vector<raster::Rgba16>& pixels) {
  Stage stage("encode");
  const auto stride = static_cast<std::ptrdiff_t>(width) * 4; // samples
  const std::uint16_t* last = pixels.data()->data() + (static_cast<std::size_t>(height) - 1) * stride;
  std::string out;
  if (isPng(path)) {
    out = encodePng16(width, height, 4, last, -stride, !opaque(pixels));
  } else if (std::string error; !oiioPlugin(("writing " + path.filename().string()).c_str())
                                     .encode16(path.c_str(), width, height, 4, last, -stride * 2, out, error)) {
    fail(path, error);
  }
  stage.next("write");
  writeBytes(path, out);
}

void writeDepth(const fs::path& path, const raster::Framebuffer& fb) {
  const int w = fb.width(), h = fb.height();
  std::vector<float> depth(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y) // top row first (the framebuffer: bottom first)
    for (int x = 0; x < w; ++x) depth[static_cast<std::size_t>(y) * w + x] = fb.depth(x, h - 1 - y);
  if (isPng(path)) fail(path, "expected a float image format for depth (.exr, .tif), not PNG");
  std::string out, error;
  if (!oiioPlugin(("writing " + path.filename().string()).c_str())
           .encodeFloat(path.c_str(), w, h, 1, depth.data(), static_cast<std::ptrdiff_t>(w) * 4, out, error))
    fail(path, error);
  writeBytes(path, out);
}

void writeText(const fs::path& path, const std::string& text) { writeBytes(path, text); }

void writeBytes(const fs::path& path, std::string_view bytes) {
  prepare(path);
  const fs::path tmp = temporaryFor(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(path, "cannot write: " + reason(errno));
  std::size_t done = 0;
  int err = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      err = n < 0 ? errno : ENOSPC;
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0 && !err) err = errno;
  if (err) {
    std::error_code ec;
    fs::remove(tmp, ec);
    fail(path, "cannot write: " + reason(err));
  }
  commit(tmp, path);
}

} // namespace nprt::imageio
