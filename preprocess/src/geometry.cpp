#include "nprt/preprocess/geometry.hpp"

#include "nprt/core/parallel.hpp"

#include <glm/glm.hpp>

namespace nprt::preprocess {

VertexTriangles vertexTriangles(std::size_t vertexCount, const std::vector<Triangle>& triangles) {
  VertexTriangles vt;
  vt.offsets.assign(vertexCount + 1, 0);
  for (const Triangle& t : triangles)
    for (Index v : t) ++vt.offsets[v + 1];
  for (std::size_t v = 0; v < vertexCount; ++v) vt.offsets[v + 1] += vt.offsets[v];
  vt.items.resize(vt.offsets[vertexCount]);
  std::vector<Index> fill(vt.offsets.begin(), vt.offsets.end() - 1);
  for (Index f = 0; f < triangles.size(); ++f)
    for (Index v : triangles[f]) vt.items[fill[v]++] = f;
  return vt;
}

MeshGeometry::MeshGeometry(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles)
    : positions_(positions), triangles_(triangles) {}

// Each quantity straight from the positions, in parallel: no intermediate array (at 6 M
// triangles the crosses alone would hold 144 MB while an estimator runs).
const std::vector<double>& MeshGeometry::faceAreas() {
  std::call_once(faceAreas_.once, [&] {
    faceAreas_.value.resize(faceCount());
    parallel::forRange<std::size_t>(0, faceCount(), 4096, [&](const auto& r) {
      for (std::size_t f = r.begin(); f != r.end(); ++f)
        faceAreas_.value[f] = 0.5 * glm::length(faceCross(positions_, triangles_[f]));
    });
  });
  return faceAreas_.value;
}

const std::vector<glm::dvec3>& MeshGeometry::faceNormals() {
  std::call_once(faceNormals_.once, [&] {
    faceNormals_.value.resize(faceCount());
    parallel::forRange<std::size_t>(0, faceCount(), 4096, [&](const auto& r) {
      for (std::size_t f = r.begin(); f != r.end(); ++f) {
        const glm::dvec3 x = faceCross(positions_, triangles_[f]);
        const double len = glm::length(x);
        faceNormals_.value[f] = len > 0 ? x / len : glm::dvec3(0);
      }
    });
  });
  return faceNormals_.value;
}

// Corner k of face f at 3 f + k, by geometry.hpp's corner(); each quantity only when asked for
// (Rusinkiewicz's weights need no angles: their atan2 and their memory would cost it a third).
template <class Field> void MeshGeometry::fillCorners(std::vector<double>& out, bool angles, Field field) {
  out.resize(3 * faceCount());
  parallel::forRange<std::size_t>(0, faceCount(), 4096, [&](const auto& r) {
    for (std::size_t f = r.begin(); f != r.end(); ++f)
      for (int k = 0; k < 3; ++k) {
        const Triangle& t = triangles_[f];
        out[3 * f + k] = field(corner(glm::dvec3(positions_[t[k]]), glm::dvec3(positions_[t[(k + 1) % 3]]),
                                      glm::dvec3(positions_[t[(k + 2) % 3]]), angles));
      }
  });
}

const std::vector<double>& MeshGeometry::cornerAngles() {
  std::call_once(cornerAngles_.once,
                 [&] { fillCorners(cornerAngles_.value, true, [](const Corner& c) { return c.angle; }); });
  return cornerAngles_.value;
}

const std::vector<double>& MeshGeometry::cornerMixedAreas() {
  std::call_once(cornerMixedAreas_.once,
                 [&] { fillCorners(cornerMixedAreas_.value, false, [](const Corner& c) { return c.mixedArea; }); });
  return cornerMixedAreas_.value;
}

const VertexTriangles& MeshGeometry::vertexTriangles() {
  std::call_once(vertexTriangles_.once,
                 [&] { vertexTriangles_.value = preprocess::vertexTriangles(vertexCount(), triangles_); });
  return vertexTriangles_.value;
}

const Connectivity& MeshGeometry::connectivity() {
  std::call_once(connectivity_.once,
                 [&] { connectivity_.value = std::make_unique<Connectivity>(vertexCount(), triangles_); });
  return *connectivity_.value;
}

const std::vector<glm::vec3>& MeshGeometry::vertexNormals(NormalWeighting weighting) {
  Cached<std::vector<glm::vec3>>& c = vertexNormals_[static_cast<std::size_t>(weighting)];
  std::call_once(c.once, [&] { c.value = preprocess::vertexNormals(positions_, triangles_, weighting); });
  return c.value;
}

} // namespace nprt::preprocess
