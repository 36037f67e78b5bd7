#include "nprt/preprocess/feature_edges.hpp"
#include "nprt/core/parallel.hpp"

#include "nprt/preprocess/geometry.hpp"

#include <glm/glm.hpp>

#include <cmath>

namespace nprt::preprocess {

FeatureEdges featureEdges(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                          float creaseDegrees) {
  MeshGeometry g(positions, triangles);
  return featureEdges(g, creaseDegrees);
}

FeatureEdges featureEdges(MeshGeometry& g, float creaseDegrees) {
  const std::vector<glm::vec3>& positions = g.positions();
  const std::vector<Triangle>& triangles = g.triangles();
  const Connectivity& c = g.connectivity();
  FeatureEdges e;
  const double cosLimit = std::cos(creaseDegrees * 3.14159265358979323846 / 180.0);
  // Sized once (at 6 M triangles each doubling would hold two copies of 150 MB for a moment).
  std::size_t edgeCount = 0;
  for (Index h = 0; h < c.halfEdgeCount(); ++h) edgeCount += c.twin(h) == Connectivity::kNone || c.twin(h) > h;
  e.vertices.reserve(edgeCount), e.faces.reserve(edgeCount), e.boundary.reserve(edgeCount), e.crease.reserve(edgeCount);
  for (Index h = 0; h < c.halfEdgeCount(); ++h) {
    const Index t = c.twin(h);
    if (t != Connectivity::kNone && t < h) continue; // each interior edge once
    e.vertices.push_back({c.from(h), c.to(h)});
    e.faces.push_back({Connectivity::face(h), t == Connectivity::kNone ? FeatureEdges::kNone : Connectivity::face(t)});
    const bool open = t == Connectivity::kNone;
    bool crease = false;
    if (!open) {
      // The crosses, not the cached unit normals: one division fewer, and no 24 bytes per face
      // held for the edges' sake (at 6 M triangles, 144 MB).
      const glm::dvec3 a = faceCross(positions, triangles[Connectivity::face(h)]);
      const glm::dvec3 b = faceCross(positions, triangles[Connectivity::face(t)]);
      const double la = glm::length(a), lb = glm::length(b);
      crease = la > 0 && lb > 0 && glm::dot(a, b) / (la * lb) < cosLimit;
    }
    e.boundary.push_back(open);
    e.crease.push_back(crease);
  }
  return e;
}

std::vector<std::uint8_t> silhouetteEdges(const FeatureEdges& e, const std::vector<glm::vec3>& positions,
                                          const std::vector<Triangle>& triangles, const Viewpoint& view) {
  // Each face's side once (a viewer pays this every frame), then each edge compares its two.
  std::vector<std::uint8_t> facing(triangles.size());
  parallel::forRange<std::size_t>(0, triangles.size(), 4096, [&](const auto& r) {
    for (std::size_t f = r.begin(); f != r.end(); ++f) {
      const Triangle& t = triangles[f];
      const glm::dvec3 v =
          view.direction ? glm::dvec3(view.eye) : glm::dvec3(view.eye) - glm::dvec3(positions[t[0]]); // in double
      facing[f] = glm::dot(faceCross(positions, t), v) > 0;
    }
  });
  std::vector<std::uint8_t> s(e.vertices.size(), 0);
  parallel::forRange<std::size_t>(0, s.size(), 8192, [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i)
      if (e.faces[i][1] != FeatureEdges::kNone) s[i] = facing[e.faces[i][0]] != facing[e.faces[i][1]];
  });
  return s;
}

} // namespace nprt::preprocess
