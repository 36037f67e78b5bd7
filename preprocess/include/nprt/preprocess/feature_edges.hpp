#pragma once
// Feature edges for line drawings: boundary edges, crease edges (dihedral angle above a
// threshold), and, for a given eye, silhouette edges (between a front- and a back-facing face).

#include "nprt/preprocess/geometry.hpp"
#include "nprt/preprocess/mesh.hpp"

#include <array>
#include <vector>

namespace nprt::preprocess {

/// The default crease threshold: the angle between the two face normals, in degrees, measured
/// (bench/crease_study.py, docs/crease-angle.md): the fandisk's designed edges stay from 30 to 70
/// degrees (710 edges at 40, 699 at 60, 693 at 70), the quad torus's facets to 60, while the
/// smooth meshes' false creases fall steadily (horse 698 at 40, 289 at 60; bunny 539, 110); 60
/// keeps every CAD feature but 11 of the fandisk's and drops 59-80% of the speckle.
inline constexpr float kDefaultCreaseDegrees = 60.0F;

struct FeatureEdges {
  std::vector<std::array<Index, 2>> vertices; ///< every manifold edge, once
  std::vector<std::array<Index, 2>> faces;    ///< its one (boundary: second = kNone) or two faces
  std::vector<std::uint8_t> boundary, crease; ///< per edge
  static constexpr Index kNone = ~Index{0};
};

/// Every edge with its faces, and which are boundary or crease edges. Non-manifold edges (three or
/// more faces) are listed as boundary edges: they are where the surface is not a sheet.
FeatureEdges featureEdges(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                          float creaseDegrees = kDefaultCreaseDegrees);
/// The same on a mesh whose geometry is shared (its connectivity is built once).
FeatureEdges featureEdges(MeshGeometry& geometry, float creaseDegrees = kDefaultCreaseDegrees);

/// Where the view comes from: an eye point (a perspective camera), or for an orthographic camera
/// the unit direction towards the viewer that every point shares.
struct Viewpoint {
  glm::vec3 eye{0.0F}; ///< the eye point, or the direction when `direction`
  bool direction = false;
  Viewpoint() = default;
  Viewpoint(const glm::vec3& eyePoint) : eye(eyePoint) {} // NOLINT: an eye point is a viewpoint
  static Viewpoint towards(const glm::vec3& unit) {
    Viewpoint v;
    v.eye = unit, v.direction = true;
    return v;
  }
  /// The vector from p towards the viewer (not normalised).
  glm::vec3 from(const glm::vec3& p) const { return direction ? eye : eye - p; }
};

/// Per edge: 1 where one face faces the viewer and the other does not (a face faces it when
/// dot(normal, view vector at its first corner) > 0).
std::vector<std::uint8_t> silhouetteEdges(const FeatureEdges& e, const std::vector<glm::vec3>& positions,
                                          const std::vector<Triangle>& triangles, const Viewpoint& view);

} // namespace nprt::preprocess
