// `nprt curvature`: principal curvatures and directions per vertex, in the mesh's own coordinates,
// as CSV, or as a PLY mesh whose vertices carry them as properties (k1, k2, and `quality` = the
// mean curvature, the property MeshLab colours by with "Colorize by vertex quality"); then the
// summary statistics of the valid vertices on stdout.

#include "commands.hpp"
#include "nprt/imageio/image_io.hpp"
#include "nprt/preprocess/mesh_cache.hpp"

#include "nprt/preprocess/curvature.hpp"
#include "nprt/preprocess/mesh_io.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <limits>
#include <string>

namespace nprt::app {

namespace {

template <class T> void put(std::string& out, T v) {
  static_assert(std::endian::native == std::endian::little, "the PLY is written binary_little_endian");
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

std::string curvatureCsv(const preprocess::Curvature& c) {
  std::string csv = "vertex,k1,k2,t1x,t1y,t1z,t2x,t2y,t2z,valid\n";
  char line[256];
  for (std::size_t v = 0; v < c.k1.size(); ++v) {
    std::snprintf(line, sizeof line, "%zu,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d\n", v, c.k1[v], c.k2[v], c.t1[v].x,
                  c.t1[v].y, c.t1[v].z, c.t2[v].x, c.t2[v].y, c.t2[v].z, c.valid[v] ? 1 : 0);
    csv += line;
  }
  return csv;
}

/// The mesh with, per vertex, k1, k2, T1, T2, valid and quality = (k1 + k2) / 2 (0 where invalid).
std::string curvaturePly(const preprocess::Mesh& mesh, const preprocess::Curvature& c, const std::string& comment) {
  std::string ply = "ply\nformat binary_little_endian 1.0\ncomment " + comment + "\nelement vertex " +
                    std::to_string(mesh.positions.size()) + "\n";
  for (const char* p : {"x", "y", "z", "k1", "k2", "t1x", "t1y", "t1z", "t2x", "t2y", "t2z"})
    ply += std::string("property float ") + p + "\n";
  ply += "property uchar valid\nproperty float quality\nelement face " + std::to_string(mesh.triangles.size()) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    for (int k = 0; k < 3; ++k) put(ply, mesh.positions[v][k]);
    put(ply, c.k1[v]), put(ply, c.k2[v]);
    for (int k = 0; k < 3; ++k) put(ply, c.t1[v][k]);
    for (int k = 0; k < 3; ++k) put(ply, c.t2[v][k]);
    put(ply, static_cast<std::uint8_t>(c.valid[v] ? 1 : 0));
    put(ply, c.valid[v] ? 0.5F * (c.k1[v] + c.k2[v]) : 0.0F);
  }
  for (const auto& t : mesh.triangles) {
    put(ply, std::uint8_t{3});
    for (int k = 0; k < 3; ++k) put(ply, static_cast<std::int32_t>(t[k]));
  }
  return ply;
}

/// min, mean and max of k1, k2, the mean and the Gaussian curvature over the valid vertices.
void printSummary(std::ostream& out, const preprocess::Curvature& c) {
  const std::size_t n = c.k1.size();
  const auto invalid = static_cast<std::size_t>(std::count(c.valid.begin(), c.valid.end(), std::uint8_t{0}));
  out << "quantity   " << std::setw(14) << "min" << std::setw(14) << "mean" << std::setw(13) << "max" << '\n';
  auto row = [&](const char* name, auto value) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, sum = 0;
    for (std::size_t v = 0; v < n; ++v)
      if (c.valid[v]) {
        const double x = value(v);
        lo = std::min(lo, x), hi = std::max(hi, x), sum += x;
      }
    out << std::left << std::setw(11) << name << std::right << std::setprecision(6);
    if (invalid == n)
      out << std::setw(14) << "-" << std::setw(14) << "-" << std::setw(13) << "-" << '\n';
    else
      out << std::setw(14) << lo << std::setw(14) << sum / static_cast<double>(n - invalid) << std::setw(13) << hi
          << '\n';
  };
  row("k1", [&](std::size_t v) { return double(c.k1[v]); });
  row("k2", [&](std::size_t v) { return double(c.k2[v]); });
  row("mean H", [&](std::size_t v) { return 0.5 * (double(c.k1[v]) + c.k2[v]); });
  row("Gauss K", [&](std::size_t v) { return double(c.k1[v]) * c.k2[v]; });
  out << "invalid    " << invalid << " of " << n << " vertices\n";
}

bool endsWith(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

} // namespace

int runCurvature(const CurvatureOptions& o) {
  const auto path = preprocess::resolveMesh(o.mesh);
  const preprocess::Mesh mesh = preprocess::readMeshCached(path);
  const preprocess::EstimatorOptions e = estimatorOptions(o.estimator);
  const preprocess::Curvature c = preprocess::estimateCurvature(o.estimator.name, mesh.positions, mesh.triangles, e);
  std::string lower = o.out;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char ch) { return std::tolower(ch); });
  if (endsWith(lower, ".ply"))
    imageio::writeBytes(o.out, curvaturePly(mesh, c,
                                            "nprt curvature, " + o.estimator.name + " of " + path.filename().string() +
                                                ": k1 >= k2 per vertex, quality = (k1 + k2) / 2"));
  else
    imageio::writeText(o.out, curvatureCsv(c));
  const auto invalid = std::count(c.valid.begin(), c.valid.end(), std::uint8_t{0});
  if (invalid > 0)
    std::cerr << "nprt: " << invalid << " of " << c.k1.size()
              << " vertices not estimated (valid = 0: too few neighbours for the fit, or a degenerate one-ring)\n";
  std::cerr << "nprt: curvature of " << path.string() << " (" << c.k1.size() << " vertices), " << o.estimator.name
            << ", " << preprocess::normalWeightingName(e.normals) << " normals -> " << o.out << '\n';
  printSummary(std::cout, c);
  return 0;
}

} // namespace nprt::app
