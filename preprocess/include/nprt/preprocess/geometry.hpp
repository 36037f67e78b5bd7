#pragma once
// The geometry of one triangle mesh, each quantity computed once, on first request, and then
// shared by whoever asks: the estimators, the vertex normals, the feature edges (geometry-central's
// "require a quantity" habit). Requests are thread-safe (std::call_once per quantity) and return
// references that live as long as the MeshGeometry.
//
// Every quantity is computed in double from the float positions with exactly the operations its
// users used before it was shared, so that sharing changed no result:
//   face area     |cross| / 2, cross = (p1 - p0) x (p2 - p0) (faceCross);
//   face normal   cross / |cross| (0 for a degenerate face);
//   corner k of face f, at 3 f + k, with a = p(k+1) - p(k), b = p(k+2) - p(k):
//     angle       atan2(|a x b|, a . b);
//     mixed area  Meyer, Desbrun, Schroeder, Barr 2003, Fig. 4: the corner's part of its triangle's
//                 area, the Voronoi region (|a|^2 cot C + |b|^2 cot B) / 8 in a non-obtuse
//                 triangle, else A / 2 at the obtuse corner and A / 4 at the others; 0 for a
//                 degenerate corner. The three corners of a triangle sum to its area.

#include "nprt/preprocess/connectivity.hpp"
#include "nprt/preprocess/mesh.hpp"
#include "nprt/preprocess/normals.hpp"

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cmath>
#include <memory>
#include <mutex>
#include <vector>

namespace nprt::preprocess {

/// (p1 - p0) x (p2 - p0) in double: every face quantity is made of it.
inline glm::dvec3 faceCross(const std::vector<glm::vec3>& p, const Triangle& t) {
  return glm::cross(glm::dvec3(p[t[1]]) - glm::dvec3(p[t[0]]), glm::dvec3(p[t[2]]) - glm::dvec3(p[t[0]]));
}

/// The angle between a and b, atan2(|a x b|, a . b): accurate at every angle, unlike acos.
inline double angleBetween(const glm::dvec3& a, const glm::dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

/// The corner at xi of the triangle (xi, xj, xl), from its two edges a = xj - xi, b = xl - xi
/// and their cross product: the one routine for corner angles and mixed areas (the cache's, and
/// Meyer's estimator's in its own loop).
struct Corner {
  double twiceArea;  ///< |a x b|
  double angle;      ///< atan2(|a x b|, a . b)
  double cotJ, cotL; ///< the cotangents at xj and xl
  double mixedArea;  ///< Meyer et al. 2003, Fig. 4; 0 for a degenerate corner
};
/// `withAngle` false: angle left 0 (its atan2 is most of the cost where only the area is wanted).
inline Corner corner(const glm::dvec3& xi, const glm::dvec3& xj, const glm::dvec3& xl, bool withAngle = true) {
  const glm::dvec3 a = xj - xi, b = xl - xi, e = xl - xj;
  Corner c{glm::length(glm::cross(a, b)), 0, 0, 0, 0};
  if (withAngle) c.angle = std::atan2(c.twiceArea, glm::dot(a, b));
  if (!(c.twiceArea > 0)) return c;
  const double cotI = glm::dot(a, b) / c.twiceArea;
  c.cotJ = glm::dot(-a, e) / c.twiceArea, c.cotL = glm::dot(-b, -e) / c.twiceArea;
  const double triArea = 0.5 * c.twiceArea;
  if (cotI < 0) // obtuse at xi
    c.mixedArea = triArea / 2;
  else if (c.cotJ < 0 || c.cotL < 0) // obtuse elsewhere
    c.mixedArea = triArea / 4;
  else // the Voronoi region: (|a|^2 cot L + |b|^2 cot J) / 8
    c.mixedArea = (glm::dot(a, a) * c.cotL + glm::dot(b, b) * c.cotJ) / 8;
  return c;
}

/// Vertex -> incident triangles as compressed rows: triangles of v are
/// items[offsets[v]] .. items[offsets[v + 1] - 1], in increasing order.
struct VertexTriangles {
  std::vector<Index> offsets, items;
};
VertexTriangles vertexTriangles(std::size_t vertexCount, const std::vector<Triangle>& triangles);

class MeshGeometry {
public:
  /// Keeps references to both arrays: they must outlive this object and stay unchanged.
  MeshGeometry(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles);
  MeshGeometry(const MeshGeometry&) = delete;
  MeshGeometry& operator=(const MeshGeometry&) = delete;

  const std::vector<glm::vec3>& positions() const { return positions_; }
  const std::vector<Triangle>& triangles() const { return triangles_; }
  std::size_t vertexCount() const { return positions_.size(); }
  std::size_t faceCount() const { return triangles_.size(); }

  const std::vector<double>& faceAreas();        ///< #F
  const std::vector<glm::dvec3>& faceNormals();  ///< #F unit, or 0
  const std::vector<double>& cornerAngles();     ///< 3 #F, radians
  const std::vector<double>& cornerMixedAreas(); ///< 3 #F
  const VertexTriangles& vertexTriangles();
  const Connectivity& connectivity();
  /// #V unit normals of that weighting (normals.hpp).
  const std::vector<glm::vec3>& vertexNormals(NormalWeighting weighting);

private:
  template <class T> struct Cached {
    std::once_flag once;
    T value;
  };
  const std::vector<glm::vec3>& positions_;
  const std::vector<Triangle>& triangles_;
  template <class Field> void fillCorners(std::vector<double>& out, bool angles, Field field);
  Cached<std::vector<glm::dvec3>> faceNormals_;
  Cached<std::vector<double>> faceAreas_, cornerAngles_, cornerMixedAreas_;
  Cached<preprocess::VertexTriangles> vertexTriangles_;
  Cached<std::unique_ptr<Connectivity>> connectivity_;
  std::array<Cached<std::vector<glm::vec3>>, 3> vertexNormals_;
};

} // namespace nprt::preprocess
