#pragma once
// Reading an input file whole: only a regular file, and only as many bytes as its size says. A
// folder, a device or a pipe would otherwise read as empty (a folder given as a manifest became an
// empty batch) or for as long as it gives bytes (a link to /dev/zero).

#include "nprt/core/error.hpp"

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

namespace nprt {

/// The bytes of `path`; throws FileError naming `what` ("a mesh file", "a manifest") when it is
/// not a regular file, is larger than `limit` bytes or cannot be read.
inline std::string readRegularFile(const std::filesystem::path& path, const std::string& what,
                                   std::uintmax_t limit = std::uintmax_t(1) << 40) {
  namespace fs = std::filesystem;
  const std::string name = path.string();
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) throw FileError(name, 0, "cannot read: " + ec.message());
  if (!fs::exists(st)) throw FileError(name, 0, "cannot open: no such file (expected " + what + ")");
  if (fs::is_directory(st)) throw FileError(name, 0, "expected " + what + ", found a directory");
  if (!fs::is_regular_file(st))
    throw FileError(name, 0, "expected " + what + " (a regular file, not a device, pipe or socket)");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw FileError(name, 0, std::string("cannot open: ") + std::strerror(errno));
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw FileError(name, 0, "cannot read its size: " + ec.message());
  if (size > limit)
    throw FileError(
        name, 0, "expected " + what + " of at most " + std::to_string(limit) + " bytes, found " + std::to_string(size));
  std::string bytes(static_cast<std::size_t>(size), '\0');
  f.read(bytes.data(), static_cast<std::streamsize>(size));
  if (f.bad() || static_cast<std::uintmax_t>(f.gcount()) != size) throw FileError(name, 0, "read error");
  return bytes;
}

} // namespace nprt
