#include "nprt/preprocess/mesh_io.hpp"

#include "nprt/core/error.hpp"
#include "nprt/core/file.hpp"
#include "nprt/core/suggest.hpp"
#include "readers.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

namespace nprt::preprocess {

namespace fs = std::filesystem;

namespace {
/// The reader of an extension (with or without its dot, any case), or null.
const detail::MeshReader* readerFor(std::string_view ext) {
  std::string e(ext);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (!e.empty() && e.front() == '.') e.erase(0, 1);
  for (const detail::MeshReader& r : detail::kMeshReaders)
    if (r.extension == e) return &r;
  return nullptr;
}
} // namespace

std::string meshExtensions() {
  std::string s;
  const std::size_t n = std::size(detail::kMeshReaders);
  for (std::size_t i = 0; i < n; ++i)
    s.append(i == 0 ? "" : i + 1 == n ? " or " : ", ").append(".").append(detail::kMeshReaders[i].extension);
  return s;
}

Mesh readMeshFromMemory(std::string_view bytes, const std::string& name, std::string_view ext) {
  if (const detail::MeshReader* r = readerFor(ext)) return r->read(bytes, name);
  throw FileError(name, 0, "expected a mesh file ending in " + meshExtensions());
}

std::string readMeshFile(const fs::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw FileError(name, 0, "expected a mesh file, found a directory");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw FileError(name, 0, std::string("cannot open: ") + std::strerror(errno));
  // Only a regular file, and only as many bytes as it has: a link to /dev/zero or a pipe would
  // otherwise be read for as long as it gives bytes (2.2 GB in 17 s before the magic check).
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::is_regular_file(st))
    throw FileError(name, 0, "expected a regular file (not a device, pipe or socket)");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw FileError(name, 0, "cannot read its size: " + ec.message());
  std::string bytes(static_cast<std::size_t>(size), '\0');
  f.read(bytes.data(), static_cast<std::streamsize>(size));
  if (f.bad() || static_cast<std::uintmax_t>(f.gcount()) != size) throw FileError(name, 0, "read error");
  return bytes;
}

Mesh readMesh(const fs::path& path) {
  return readMeshFromMemory(readMeshFile(path), path.string(), path.extension().string());
}

namespace {
// The folders of NPRT_MODEL_PATH, each once (the defaults name the source tree's twice from it).
std::vector<fs::path> modelDirs() {
  std::error_code ec;
  std::vector<fs::path> dirs;
  auto addDir = [&](const fs::path& d) { // each folder once (the defaults name the source tree's twice from it)
    const fs::path key = fs::weakly_canonical(d, ec);
    for (const fs::path& k : dirs)
      if (fs::weakly_canonical(k, ec) == key) return;
    dirs.push_back(d);
  };
  const char* env = std::getenv("NPRT_MODEL_PATH");
  if (env && *env) {
    std::string s(env);
    std::size_t start = 0;
    while (start <= s.size()) {
      std::size_t end = s.find(':', start);
      if (end == std::string::npos) end = s.size();
      if (end > start) addDir(s.substr(start, end - start));
      start = end + 1;
    }
  } else {
    addDir("data/models"), addDir("../shared/meshes");
#ifdef NPRT_SOURCE_DIR
    addDir(fs::path(NPRT_SOURCE_DIR) / "data/models");
    addDir(fs::path(NPRT_SOURCE_DIR) / "../shared/meshes");
#endif
  }
  return dirs;
}
} // namespace

fs::path resolveMesh(const std::string& pathOrName) {
  std::error_code ec;
  if (fs::exists(pathOrName, ec)) return pathOrName;
  if (pathOrName.find('/') != std::string::npos || fs::path(pathOrName).has_extension())
    throw UsageError(pathOrName + ": no such file");
  const std::vector<fs::path> dirs = modelDirs();
  for (const fs::path& d : dirs)
    for (const detail::MeshReader& r : detail::kMeshReaders) {
      std::string file = pathOrName;
      file.append(".").append(r.extension);
      fs::path p = d / file;
      if (fs::is_regular_file(p, ec)) return p;
    }
  // Not found: the names that are there, and the nearest of them.
  std::set<std::string> names;
  for (const fs::path& d : dirs)
    for (const auto& entry : fs::directory_iterator(d, ec)) {
      const std::string ext = entry.path().extension().string();
      const bool mesh = std::any_of(std::begin(detail::kMeshReaders), std::end(detail::kMeshReaders),
                                    [&](const detail::MeshReader& r) {
                                      return ext.size() == r.extension.size() + 1 && ext[0] == '.' &&
                                             std::string_view(ext).substr(1) == r.extension;
                                    });
      if (entry.is_regular_file(ec) && mesh) names.insert(entry.path().stem().string());
    }
  // The folders searched, each as it resolves, those that exist (all, when none does).
  std::string tried, known;
  for (const fs::path& d : dirs)
    if (fs::is_directory(d, ec)) tried.append(tried.empty() ? "" : ":").append(fs::weakly_canonical(d, ec).string());
  if (tried.empty())
    for (const fs::path& d : dirs) tried.append(tried.empty() ? "" : ":").append(d.string());
  for (const std::string& n : names) known.append(known.empty() ? "" : ", ").append(n);
  const std::string nearest = nearestName(pathOrName, names);
  throw UsageError(pathOrName + ": no such file, and no mesh of that name in NPRT_MODEL_PATH (" + tried + ")" +
                   (names.empty()     ? "; it holds no meshes"
                    : nearest.empty() ? "; it holds " + known
                                      : ": did you mean '" + nearest + "'? It holds " + known));
}

MeshSidecar readSidecar(const fs::path& mesh) {
  std::error_code ec;
  MeshSidecar s;
  fs::path file = fs::path(mesh).replace_extension(".nprt");
  if (!fs::is_regular_file(file, ec)) {
    // A mesh of the model path (found by name, say) may have its sidecar in another of its folders.
    file.clear();
    const std::vector<fs::path> dirs = modelDirs();
    const fs::path folder = fs::weakly_canonical(fs::absolute(mesh, ec).parent_path(), ec);
    const bool inModelPath =
        std::any_of(dirs.begin(), dirs.end(), [&](const fs::path& d) { return fs::weakly_canonical(d, ec) == folder; });
    for (const fs::path& d : inModelPath ? dirs : std::vector<fs::path>{})
      if (fs::is_regular_file(d / (mesh.stem().string() + ".nprt"), ec)) {
        file = d / (mesh.stem().string() + ".nprt");
        break;
      }
  }
  if (file.empty()) return s;
  s = parseSidecar(readRegularFile(file, "a sidecar (key = value lines)", 1 << 20), file.string());
  s.file = file;
  return s;
}

MeshSidecar parseSidecar(const std::string& text, const std::string& name) {
  MeshSidecar s;
  std::istringstream in(text);
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    if (const std::size_t hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    auto trim = [](std::string t) {
      const std::size_t a = t.find_first_not_of(" \t\r"), b = t.find_last_not_of(" \t\r");
      return a == std::string::npos ? std::string() : t.substr(a, b - a + 1);
    };
    line = trim(line);
    if (line.empty()) continue;
    const std::size_t eq = line.find('=');
    const std::string key = trim(line.substr(0, eq)), value = eq == std::string::npos ? "" : trim(line.substr(eq + 1));
    if (eq == std::string::npos || (key != "up" && key != "rotate" && key != "view"))
      throw FileError(name, n, "expected 'up = AXIS', 'rotate = RX,RY,RZ' or 'view = AZ,EL', found '" + line + "'");
    if (key == "up") {
      static const char* const axes[] = {"x", "y", "z", "+x", "+y", "+z", "-x", "-y", "-z"};
      if (std::find(std::begin(axes), std::end(axes), value) == std::end(axes))
        throw FileError(name, n, "expected the up axis x, y, z, -x, -y or -z, found '" + value + "'");
      s.up = value[0] == '+' ? value.substr(1) : value;
      continue;
    }
    // Comma-separated angles in degrees, each within +-1e6.
    auto angles = [&](auto& r, const char* what) {
      const int count = static_cast<int>(r.size());
      std::size_t at = 0;
      for (int k = 0; k < count; ++k) {
        const std::size_t end = k + 1 < count ? value.find(',', at) : value.size();
        const std::string part = end == std::string::npos ? std::string() : trim(value.substr(at, end - at));
        auto [p, ec] = std::from_chars(part.data(), part.data() + part.size(), r[static_cast<std::size_t>(k)]);
        if (part.empty() || ec != std::errc() || p != part.data() + part.size() ||
            !(std::abs(r[static_cast<std::size_t>(k)]) <= 1e6F))
          throw FileError(name, n,
                          std::string("expected ") + what + " in degrees (within +-1e6), found '" + value + "'");
        at = end + 1;
      }
    };
    if (key == "view") {
      std::array<float, 2> v{};
      angles(v, "two angles AZ,EL");
      s.view = v;
      continue;
    }
    std::array<float, 3> r{};
    angles(r, "three angles RX,RY,RZ");
    s.rotate = r;
  }
  return s;
}

} // namespace nprt::preprocess
