#pragma once
// The curves of a line drawing, found on the mesh in object space (rtsc's set, Rusinkiewicz and
// DeCarlo): mesh-edge lines (silhouette edges, boundaries, creases), and curves through the faces
// as zero sets of per-vertex quantities interpolated linearly along the edges:
//   contour     n.v = 0 (v the unit vector to the eye), where the radial curvature kr > 0:
//               Koenderink 1984, a contour with kr < 0 is always hidden (rtsc's test_c);
//   suggestive  kr = 0 where Dw kr > t / featureSize^2 and n.v > 0 (DeCarlo et al. 2003; the
//               derivative as DeCarlo et al. 2004 give it, rtsc's sctest with sug_thresh = t);
//   ridge       the maximum-magnitude principal curvature km > 0 at its maximum along its own
//               direction: dkm/dtm = 0 crossing from + to - (Ohtake et al. 2004, as rtsc draws
//               it), where km > t / featureSize (rtsc's rv_thresh = t);
//   valley      the same for km < 0 at its minimum;
//   apparent-ridge  Judd, Durand and Adelson 2007: maxima of the view-dependent curvature q1 (the
//               largest eigenvalue of Q^T Q, Q = S P^-1 the shape operator seen through the
//               projection P of the tangent plane onto the image plane) along its direction t1,
//               where q1 > t / featureSize^2 (rtsc's ar_thresh = t); Dt1 q1 by rtsc's one-ring
//               differences, projected.
// Curvature and its derivatives: Rusinkiewicz 2004 (rusinkiewicz2004 with Max 1999 normals,
// curvatureDerivatives), rtsc's estimator. featureSize is rtsc's: the median edge length.
// Every segment end carries a key: two ends with equal keys of the same type are the same point
// (a mesh vertex, the crossing on a mesh edge, a face centre), which chaining (chains.hpp) joins.

#include "nprt/preprocess/curvature.hpp"
#include "nprt/preprocess/feature_edges.hpp"
#include "nprt/preprocess/geometry.hpp"
#include "nprt/preprocess/mesh.hpp"

#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace nprt::preprocess {

/// The line types, one table line each: the enum's name, the name users type, and where the lines
/// lie: along mesh edges (found per edge from its two faces) or through faces (zero sets of a
/// per-vertex quantity, found per face). A new type is its line here and its extraction below.
#define NPRT_LINE_TYPES(X)                                                                                             \
  X(Silhouette, "silhouette", Edges)                                                                                   \
  X(Boundary, "boundary", Edges)                                                                                       \
  X(Crease, "crease", Edges)                                                                                           \
  X(Contour, "contour", Faces)                                                                                         \
  X(Suggestive, "suggestive", Faces)                                                                                   \
  X(Ridge, "ridge", Faces)                                                                                             \
  X(Valley, "valley", Faces)                                                                                           \
  X(ApparentRidge, "apparent-ridge", Faces)

#define NPRT_LINE_TYPE_ENUM(e, name, where) e,
enum class LineType : std::uint8_t { NPRT_LINE_TYPES(NPRT_LINE_TYPE_ENUM) };
#undef NPRT_LINE_TYPE_ENUM
#define NPRT_LINE_TYPE_ONE(e, name, where) +1
inline constexpr int kLineTypeCount = 0 NPRT_LINE_TYPES(NPRT_LINE_TYPE_ONE);
#undef NPRT_LINE_TYPE_ONE

/// The names users type, in the enum's order (core/names.hpp's convention).
constexpr std::array<std::string_view, kLineTypeCount> namesOf(LineType) {
#define NPRT_LINE_TYPE_NAME(e, name, where) name,
  return {NPRT_LINE_TYPES(NPRT_LINE_TYPE_NAME)};
#undef NPRT_LINE_TYPE_NAME
}

/// The curves through faces (not mesh edges): contour, suggestive, ridge, valley, apparent-ridge.
constexpr bool throughFaces(LineType t) {
  enum Where { Edges, Faces };
#define NPRT_LINE_TYPE_WHERE(e, name, where) where,
  constexpr Where kWhere[] = {NPRT_LINE_TYPES(NPRT_LINE_TYPE_WHERE)};
#undef NPRT_LINE_TYPE_WHERE
  return kWhere[static_cast<int>(t)] == Faces;
}

std::string_view lineTypeName(LineType t); ///< "silhouette", ..., "valley"
/// Every name, in the enum's order.
const std::vector<std::string_view>& lineTypeNames();
std::optional<LineType> findLineType(std::string_view name);

struct LineTypeSet {
  std::uint32_t bits = 0;
  bool has(LineType t) const { return (bits >> static_cast<int>(t)) & 1U; }
  LineTypeSet& add(LineType t) {
    bits |= 1U << static_cast<int>(t);
    return *this;
  }
  bool any() const { return bits != 0; }
  /// Contours (their kr test), suggestive contours, ridges and valleys read the curvature.
  bool needsCurvature() const;
  bool operator==(const LineTypeSet&) const = default;
};

/// Every threshold, dimensionless as rtsc's are (its defaults); the mesh's feature size scales them.
struct LineThresholds {
  float suggestive = 0.01F; ///< Dw kr > suggestive / featureSize^2 (rtsc's sug_thresh)
  float ridge = 0.1F;       ///< |km| > ridge / featureSize (rtsc's rv_thresh)
  float apparent = 0.1F;    ///< q1 > apparent / featureSize^2 (rtsc's ar_thresh)
  float creaseDegrees = kDefaultCreaseDegrees;
  /// Contours only where kr > 0 (rtsc's test_c; the rest is hidden by theory): false keeps the
  /// whole zero set of n.v, closed loops on a closed mesh.
  bool contourTest = true;
};

/// Segments: 2 points each, with their type and the keys of their two ends.
struct LineSegments {
  std::vector<glm::vec3> points;
  std::vector<LineType> types;
  std::vector<std::array<std::uint64_t, 2>> ends;
  std::size_t size() const { return types.size(); }
  void clear() { points.clear(), types.clear(), ends.clear(); }
  void append(const LineSegments& other);
};

/// What extraction needs of a mesh, computed once: connectivity's edges, and for the curvature
/// lines normals, curvature, its derivatives and the view-independent ridges and valleys.
struct LineMesh {
  std::vector<glm::vec3> positions;
  std::vector<Triangle> triangles;
  LineTypeSet types;
  LineThresholds thresholds;
  FeatureEdges edges;
  Curvature curvature; ///< rusinkiewicz2004, its normals (Max 1999) those of n.v
  std::vector<std::array<float, 4>> derivatives;
  float featureSize = 0;       ///< median edge length
  VertexTriangles vertexFaces; ///< for apparent ridges' one-ring differences
  LineSegments ridges;         ///< ridges and valleys (view-independent), when asked for
};

/// Throws nprt::Error for a threshold that is negative or not finite, or a crease angle outside 0..180.
void checkThresholds(const LineThresholds& t);

/// `edges`, when given, are featureEdges(positions, triangles, thresholds.creaseDegrees) made
/// before (a cache's), used instead of making them again.
LineMesh makeLineMesh(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                      LineTypeSet types, const LineThresholds& thresholds = {}, const FeatureEdges* edges = nullptr);

/// Whether a line set reads the feature edges (silhouettes, boundaries, creases).
bool needsFeatureEdges(LineTypeSet types);

/// The segments of every type in mesh.types for a viewpoint (model space: an eye point, or an
/// orthographic camera's direction), in a fixed order (by type, then face or edge): the same for
/// every thread count. Ridges and valleys do not depend on the view (they are found once, in
/// makeLineMesh, and copied).
void extractLines(const LineMesh& mesh, const Viewpoint& view, LineSegments& out);

/// The ridges and valleys alone (what makeLineMesh keeps).
LineSegments ridgesAndValleys(const LineMesh& mesh);

/// How curved the surface is under segment i: the mean over the vertices its two end keys name
/// (an edge's two, a face's three) of the larger principal curvature magnitude max(|k1|, |k2|);
/// 0 when the mesh's curvature was not computed (mesh-edge lines alone).
float segmentCurvature(const LineMesh& mesh, const LineSegments& segments, std::size_t i);

/// rtsc's feature size: the median length of the faces' sides.
float medianEdgeLength(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles);

} // namespace nprt::preprocess
