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

const std::vector<glm::dvec3>& MeshGeometry::faceCrosses() {
  std::call_once(faceCrosses_.once, [&] {
    faceCrosses_.value.resize(faceCount());
    parallel::forRange<std::size_t>(0, faceCount(), 4096, [&](const auto& r) {
      for (std::size_t f = r.begin(); f != r.end(); ++f) faceCrosses_.value[f] = faceCross(positions_, triangles_[f]);
    });
  });
  return faceCrosses_.value;
}

const std::vector<double>& MeshGeometry::faceAreas() {
  std::call_once(faceAreas_.once, [&] {
    const std::vector<glm::dvec3>& x = faceCrosses();
    faceAreas_.value.resize(faceCount());
    for (std::size_t f = 0; f < x.size(); ++f) faceAreas_.value[f] = 0.5 * glm::length(x[f]);
  });
  return faceAreas_.value;
}

const std::vector<glm::dvec3>& MeshGeometry::faceNormals() {
  std::call_once(faceNormals_.once, [&] {
    const std::vector<glm::dvec3>& x = faceCrosses();
    faceNormals_.value.resize(faceCount());
    for (std::size_t f = 0; f < x.size(); ++f) {
      const double len = glm::length(x[f]);
      faceNormals_.value[f] = len > 0 ? x[f] / len : glm::dvec3(0);
    }
  });
  return faceNormals_.value;
}

const std::vector<double>& MeshGeometry::cornerAngles() {
  std::call_once(cornerAngles_.once, [&] {
    cornerAngles_.value.resize(3 * faceCount());
    parallel::forRange<std::size_t>(0, faceCount(), 4096, [&](const auto& r) {
      for (std::size_t f = r.begin(); f != r.end(); ++f)
        for (int k = 0; k < 3; ++k) {
          const Triangle& t = triangles_[f];
          const glm::dvec3 x(positions_[t[k]]);
          cornerAngles_.value[3 * f + k] =
              angleBetween(glm::dvec3(positions_[t[(k + 1) % 3]]) - x, glm::dvec3(positions_[t[(k + 2) % 3]]) - x);
        }
    });
  });
  return cornerAngles_.value;
}

const std::vector<double>& MeshGeometry::cornerMixedAreas() {
  std::call_once(cornerMixedAreas_.once, [&] {
    cornerMixedAreas_.value.resize(3 * faceCount());
    parallel::forRange<std::size_t>(0, faceCount(), 4096, [&](const auto& r) {
      for (std::size_t f = r.begin(); f != r.end(); ++f)
        for (int k = 0; k < 3; ++k) {
          // Corner i, its neighbours j = k + 1 and l = k + 2; the cotangents of the three corners
          // from the corner's own cross product (Meyer et al. 2003, Fig. 4).
          const Triangle& t = triangles_[f];
          const glm::dvec3 xi(positions_[t[k]]), xj(positions_[t[(k + 1) % 3]]), xl(positions_[t[(k + 2) % 3]]);
          const glm::dvec3 a = xj - xi, b = xl - xi, e = xl - xj;
          const double twiceArea = glm::length(glm::cross(a, b));
          double area = 0;
          if (twiceArea > 0) {
            const double cotI = glm::dot(a, b) / twiceArea, cotJ = glm::dot(-a, e) / twiceArea,
                         cotL = glm::dot(-b, -e) / twiceArea;
            const double triArea = 0.5 * twiceArea;
            if (cotI < 0)
              area = triArea / 2;
            else if (cotJ < 0 || cotL < 0)
              area = triArea / 4;
            else
              area = (glm::dot(a, a) * cotL + glm::dot(b, b) * cotJ) / 8;
          }
          cornerMixedAreas_.value[3 * f + k] = area;
        }
    });
  });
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
