#include "mesh_builder.hpp"

#include "nprt/preprocess/mesh_io.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace nprt::preprocess::detail {

const char* badCoordinates(const glm::vec3& p) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
    return "expected finite vertex coordinates (single precision)";
  // Subnormal coordinates lose precision in every product (a face normal of 1e-42 sized edges is
  // 0 or denormal): curvature came out -inf, marked valid. Refused rather than flushed, since
  // flushing to zero would silently collapse the mesh.
  for (int c = 0; c < 3; ++c)
    if (std::fpclassify(p[c]) == FP_SUBNORMAL)
      return "expected vertex coordinates that are zero or normal single-precision numbers (magnitude >= 1.18e-38)";
  return nullptr;
}

void MeshBuilder::vertex(double x, double y, double z, std::size_t line) {
  glm::vec3 p(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  if (const char* bad = badCoordinates(p))
    throw FileError(mesh_.source, line, std::string(bad) + ", vertex " + std::to_string(mesh_.positions.size()));
  mesh_.positions.push_back(p);
}

void MeshBuilder::polygon(std::span<const std::int64_t> indices, std::size_t line) {
  const auto n = static_cast<std::int64_t>(mesh_.positions.size());
  if (indices.size() < 3)
    throw FileError(mesh_.source, line,
                    "expected a face of at least 3 vertices, found " + std::to_string(indices.size()));
  for (std::int64_t i : indices)
    if (i < 0 || i >= n)
      throw FileError(mesh_.source, line,
                      "expected vertex indices in [0, " + std::to_string(n - 1) + "], found " + std::to_string(i));
  ++mesh_.inputFaces;
  // Fan triangulation (v0, vi, vi+1): GL_TRIANGLE_FAN order, exact for convex polygons.
  for (std::size_t k = 1; k + 1 < indices.size(); ++k) {
    Triangle t{static_cast<Index>(indices[0]), static_cast<Index>(indices[k]), static_cast<Index>(indices[k + 1])};
    bool repeated = t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
    bool zeroArea = false;
    if (!repeated) {
      // Exactly zero area in double precision (collinear or coincident corners).
      glm::dvec3 a(mesh_.positions[t[0]]), b(mesh_.positions[t[1]]), c(mesh_.positions[t[2]]);
      glm::dvec3 cr = glm::cross(b - a, c - a);
      zeroArea = cr.x == 0.0 && cr.y == 0.0 && cr.z == 0.0;
    }
    if (repeated || zeroArea)
      ++mesh_.degenerateFaces;
    else
      mesh_.triangles.push_back(t);
  }
}

Mesh MeshBuilder::finish() {
  if (mesh_.inputFaces == 0) throw FileError(mesh_.source, 0, "expected at least one face, found none");
  if (mesh_.triangles.empty())
    throw FileError(mesh_.source, 0,
                    "expected at least one non-degenerate face, found only " + std::to_string(mesh_.degenerateFaces) +
                        " degenerate ones");
  // Duplicates: same vertex set as an earlier triangle, in either orientation.
  std::vector<Triangle> keys(mesh_.triangles);
  for (Triangle& k : keys) std::sort(k.begin(), k.end());
  std::sort(keys.begin(), keys.end());
  for (std::size_t i = 1; i < keys.size(); ++i)
    if (keys[i] == keys[i - 1]) ++mesh_.duplicateFaces;
  return std::move(mesh_);
}

} // namespace nprt::preprocess::detail

namespace nprt::preprocess {

Mesh meshFromArrays(std::span<const float> xyz, std::span<const std::int64_t> faces) {
  detail::MeshBuilder b("F");
  const std::size_t n = xyz.size() / 3;
  for (std::size_t v = 0; v < n; ++v) {
    const glm::vec3 p(xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]);
    if (const char* bad = detail::badCoordinates(p)) throw FileError("V[" + std::to_string(v) + "]", 0, bad);
    b.vertex(p.x, p.y, p.z, 0);
  }
  for (std::size_t f = 0; f < faces.size() / 3; ++f) {
    const std::span<const std::int64_t> face = faces.subspan(3 * f, 3);
    for (std::int64_t i : face)
      if (i < 0 || static_cast<std::uint64_t>(i) >= n)
        throw FileError("F[" + std::to_string(f) + "]", 0,
                        "expected vertex indices in [0, " + std::to_string(static_cast<std::int64_t>(n) - 1) +
                            "], found " + std::to_string(i));
    b.polygon(face, 0);
  }
  return b.finish();
}

} // namespace nprt::preprocess
