#include "nprt/shading/memory.hpp"

#include "nprt/core/error.hpp"
#include "nprt/preprocess/hatch_coordinates.hpp"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>

namespace nprt::shading {

using U = std::uint64_t;

namespace detail {
/// The draw's own buffers for a style (render_cpu.cpp, where the shaders are).
std::uint64_t drawBytes(Style style, std::size_t vertexCount, std::size_t triangles);
} // namespace detail

std::uint64_t MemoryEstimate::total() const {
  U t = 0;
  for (const Part& p : parts) t += p.bytes;
  return t;
}

std::string MemoryEstimate::describe() const {
  std::vector<Part> sorted = parts;
  std::stable_sort(sorted.begin(), sorted.end(), [](const Part& a, const Part& b) { return a.bytes > b.bytes; });
  std::string s = formatBytes(total()) + " (";
  bool first = true;
  for (const Part& p : sorted) {
    if (p.bytes == 0) continue;
    s.append(first ? "" : ", ").append(p.what).append(" ").append(formatBytes(p.bytes));
    first = false;
  }
  return s + ")";
}

MemoryEstimate estimateRenderMemory(std::size_t v, std::size_t f, const SceneOptions& o, std::uint64_t meshBytes,
                                    bool embreeLines, int framebuffers) {
  const bool hatching = styleInfo(o.style).hatching();
  const Style program = programStyle(o); // the pencil style's tonal art map is a variant of the table
  const bool tam = program == Style::PencilTam;
  const bool lines = o.lines.any();
  const U vec3 = sizeof(glm::vec3), tri = 3 * sizeof(std::uint32_t), corners = 3 * f * (2 * vec3);
  const U hatch = 3 * f * sizeof(std::array<float, 6>), faceHatch = f * sizeof(preprocess::FaceHatch);
  // LineSource: positions and triangles again, every edge with its faces and flags (about 3F/2
  // edges on a closed mesh, each found from a sorted list of 3F half-edges), segments per view.
  const U edges = 3 * f / 2 + 3;
  U lineBytes = lines ? v * vec3 + f * tri + edges * (2 * 2 * sizeof(std::uint32_t) + 2) + edges * 2 * vec3 : 0;
  // The curves through faces (preprocess/lines.hpp) hold the curvature (k1, k2, T1, T2, normal,
  // valid), its derivatives (4 floats) and the vertex -> face table, and find them with
  // the mesh's cached corner areas and per-face fits (80 bytes a face for the curvature, 88 for its
  // derivatives, at once); per view 12 (24 with apparent ridges) bytes a vertex and at most one
  // segment (41 bytes: two points, a type, two keys) a face and type.
  if (o.lines.needsCurvature()) {
    int curveTypes = 0;
    for (int t = 0; t < preprocess::kLineTypeCount; ++t)
      curveTypes += o.lines.has(static_cast<preprocess::LineType>(t)) &&
                    preprocess::throughFaces(static_cast<preprocess::LineType>(t));
    lineBytes += v * (2 * sizeof(float) + 3 * vec3 + 1 + 4 * sizeof(float) + 48 + 24) +
                 f * (3 * sizeof(double) + 80 + 88 + 41 * U(curveTypes)) + (2 * v + 1 + 3 * f) * sizeof(std::uint32_t);
  }

  // Two phases; the estimate is the larger. makeScene: the mesh, normalised positions, normals and
  // indices, lines, and for a hatching style the steps of scene.cpp, each freed before the next
  // but one: the estimator's result (k1, k2, t1, t2, normal, valid) with its working set (the
  // vertex -> triangle table, Taubin's; the other estimators add a k-ring per thread) and the
  // per-face coordinates; then those and the corners' hatch
  // attributes; then the attributes and the corners' positions and normals.
  MemoryEstimate build;
  build.parts = {{"mesh", meshBytes}, {"scene", v * 2 * vec3 + f * tri}, {"lines", lineBytes}};
  // Finding the feature edges: a Connectivity (a copy of the triangles, twins and flags per
  // half-edge, a half-edge and flags per vertex) and the sorted half-edge keys that build it.
  const U connectivity = f * tri + 3 * f * (sizeof(std::uint32_t) + 1) + v * 5 + 3 * f * 16;
  if (lines) build.parts.push_back({"feature edges", connectivity});
  // Taubin: the result, area normals summed in double, the vertex -> triangle table and face areas.
  const U result = v * (2 * sizeof(float) + 3 * vec3 + 1);
  const U working =
      v * 3 * sizeof(double) + (2 * v + 1) * sizeof(std::uint32_t) + 3 * f * sizeof(std::uint32_t) + f * sizeof(double);
  // Tonal art maps: the smoothed directions (frames, directions, weights: 4 vec3 + 1 float a
  // vertex) and the seamless offsets (one-ring lists from 6F sorted directed edges; the
  // Laplacian's triplets and matrix, about 7 entries of 16 + 12 bytes a vertex; conjugate
  // gradients' and the offsets' vectors, about 14 doubles a vertex), while the estimate lives.
  const U tamWorking = tam ? 6 * f * 8 + v * (8 + 6 * 4) + v * (4 * vec3 + 4) + v * 7 * (16 + 12) + v * 14 * 8 : 0;
  if (hatching)
    build.parts.push_back({"hatch coordinates", std::max({result + std::max(working, tamWorking) + faceHatch,
                                                          faceHatch + hatch, hatch + corners})});
  // The curvature style: the estimate, then the values and their magnitudes (the percentile's copy).
  const bool curvature = styleInfo(o.style).curvature();
  if (curvature) build.parts.push_back({"curvature", result + working + 2 * v * sizeof(float)});
  // The render: the scene (a hatching style's per-corner vertices replace the shared ones), the
  // draw's own buffers, the framebuffers, the PNG encoded in memory before it is written, Embree.
  MemoryEstimate render;
  // (with the mesh's positions and each corner's vertex beside the corners' own).
  render.parts = {{"scene", hatching ? corners + hatch + 2 * f * tri + 2 * v * vec3
                                     : v * 2 * vec3 + f * tri + (curvature ? v * 4 : 0)},
                  {"lines", lineBytes},
                  {"draw", detail::drawBytes(program, v, f)}};
  // The hatch texture; or the tonal art map (4/3 of 6 layers of RGBA a level, again as the
  // sampler's packed copy) and, while it is drawn, its 7 tones' float images, the 6 tones'
  // thresholds, the two being drawn and the grain.
  const U tamTexels = U(o.tamSize) * U(o.tamSize);
  if (hatching && !tam) render.parts.push_back({"hatch texture", U(o.hatchSize) * o.hatchSize * o.hatchLayers});
  if (tam) render.parts.push_back({"tonal art map", 2 * (tamTexels * 6 * 4 * 4 / 3) + 17 * tamTexels * 4 * 4 / 3});
  const U pixels = U(o.width) * U(o.height),
          samples = pixels * U(o.supersample) * U(o.supersample) * U(std::max(o.samples, 1));
  // The samples' framebuffers (multisampled: one a sample), the resolved one beside them (with
  // supersample) and the PNG.
  render.parts.push_back({"framebuffer", samples * 3 * sizeof(std::uint32_t) * U(framebuffers) +
                                             (o.supersample > 1 ? pixels * 3 * sizeof(std::uint32_t) : 0) +
                                             pixels * 4});
  if (curvature) render.parts.push_back({"legend", 2 * pixels * 4}); // the colours with it, and OIIO's copy
  if (embreeLines) // Embree's copy of the geometry and its BVH (about 2 nodes of 128 bytes per 4 triangles)
    render.parts.push_back({"embree", v * vec3 + f * tri + f * 64});
  return build.total() > render.total() ? build : render;
}

namespace {
/// A cgroup limit file's value; 0 for "max", none or unreadable. v1 says "no limit" with a huge
/// number (2^63 - 4096), which the minimum below then ignores.
U limitIn(const std::string& file) {
  std::ifstream in(file);
  std::string text;
  if (!(in >> text) || text == "max") return 0;
  U limit = 0;
  auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), limit);
  return ec == std::errc() ? limit : 0;
}
} // namespace

std::uint64_t availableMemory() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  U bytes = pages > 0 && page > 0 ? U(pages) * U(page) : 0;
  auto lower = [&](U limit) {
    if (limit > 0 && (bytes == 0 || limit < bytes)) bytes = limit;
  };
  // This process's own cgroup (/proc/self/cgroup: "0::/PATH" for v2, "N:memory:/PATH" or
  // "N:...,memory,...:/PATH" for v1) and every ancestor of it, whose limits bind it too; where the
  // cgroup file system is mounted for this namespace, PATH's folder is not there and the walk
  // reaches the mount's root, which is then this cgroup.
  std::ifstream self("/proc/self/cgroup");
  for (std::string line; std::getline(self, line);) {
    const std::size_t c1 = line.find(':'), c2 = c1 == std::string::npos ? c1 : line.find(':', c1 + 1);
    if (c2 == std::string::npos) continue;
    const std::string controllers = std::string(",").append(line, c1 + 1, c2 - c1 - 1).append(",");
    std::string path = line.substr(c2 + 1);
    const bool v2 = controllers == ",,";
    if (!v2 && controllers.find(",memory,") == std::string::npos) continue;
    for (;;) {
      // Appended, not an operator+ chain: GCC 12 warns falsely (-Wrestrict) on the chain.
      auto file = [&](const char* root, const char* name) { return std::string(root).append(path).append(name); };
      if (v2) {
        lower(limitIn(file("/sys/fs/cgroup", "/memory.max")));
        lower(limitIn(file("/sys/fs/cgroup/unified", "/memory.max")));
      } else {
        lower(limitIn(file("/sys/fs/cgroup/memory", "/memory.limit_in_bytes")));
      }
      if (path.empty() || path == "/") break;
      const std::size_t slash = path.rfind('/');
      path = slash == 0 || slash == std::string::npos ? "/" : path.substr(0, slash);
    }
  }
  return bytes;
}

std::uint64_t residentBytes() {
  std::ifstream in("/proc/self/statm");
  U size = 0, resident = 0;
  const long page = sysconf(_SC_PAGE_SIZE);
  if (!(in >> size >> resident) || page <= 0) return 0;
  return resident * U(page);
}

std::uint64_t& startupFootprint() {
  static std::uint64_t bytes = 0;
  return bytes;
}

void addFootprint(MemoryEstimate& e) {
  // Rounded up to 16 MiB: the resident size at start-up varies by some 100 KiB from run to run,
  // and a refusal should not.
  constexpr U kStep = U{16} << 20;
  e.parts.push_back({"the process at start-up", (startupFootprint() + kStep - 1) / kStep * kStep});
  e.parts.push_back({"threads and allocator", kRuntimeBytes});
}

std::uint64_t parseBytes(const std::string& text) {
  double value = 0;
  const char* end = text.data() + text.size();
  auto [p, ec] = std::from_chars(text.data(), end, value);
  std::string unit(p, end);
  if (!unit.empty() && (unit.back() == 'B' || unit.back() == 'b')) unit.pop_back(); // "MB", "MiB", "M"
  if (unit.size() == 2 && unit[1] == 'i') unit.pop_back();
  U scale = 1;
  if (unit.size() == 1) {
    const char u = static_cast<char>(std::toupper(static_cast<unsigned char>(unit[0])));
    scale = u == 'K' ? U{1} << 10 : u == 'M' ? U{1} << 20 : u == 'G' ? U{1} << 30 : u == 'T' ? U{1} << 40 : 0;
  } else if (!unit.empty()) {
    scale = 0;
  }
  if (ec != std::errc() || p == text.data() || scale == 0 || !std::isfinite(value) || value <= 0 ||
      value * static_cast<double>(scale) >= 0x1p63)
    throw UsageError("--max-memory: expected a size such as 512M, 2G or 1000000 (bytes), found '" + text + "'");
  return static_cast<U>(value * static_cast<double>(scale));
}

std::string formatBytes(std::uint64_t bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB"};
  double v = static_cast<double>(bytes);
  int u = 0;
  while (v >= 1024 && u < 4) v /= 1024, ++u;
  char buf[32];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.2f %s", v, units[u]);
  return buf;
}

} // namespace nprt::shading
