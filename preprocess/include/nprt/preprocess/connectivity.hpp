#pragma once
// Half-edge connectivity over flat arrays (no pointers, no per-element allocation).
//
// Half-edge h = 3 f + k runs from corner k of triangle f to corner k + 1 (mod 3), so face, next and
// prev are arithmetic; only twin is stored. An undirected edge is *manifold* when it has one
// half-edge (a boundary edge) or two of opposite direction (an interior edge, twinned). Every other
// edge, shared by three or more triangles or by two of inconsistent winding, is *flagged*
// non-manifold and its half-edges stay untwinned, so every traversal stays inside one consistent
// sheet and nothing crashes. A vertex is non-manifold when its triangles form more than one fan
// around it (a bowtie) or when it touches a non-manifold edge; its one-ring iterates one fan only.

#include "nprt/preprocess/mesh.hpp"

#include <cstdint>
#include <vector>

namespace nprt::preprocess {

class Connectivity {
public:
  static constexpr Index kNone = ~Index{0};

  Connectivity(std::size_t vertexCount, const std::vector<Triangle>& triangles);

  std::size_t vertexCount() const { return vertexHalfEdge_.size(); }
  std::size_t faceCount() const { return triangles_.size(); }
  std::size_t halfEdgeCount() const { return twin_.size(); }

  static Index face(Index h) { return h / 3; }
  static Index next(Index h) { return h % 3 == 2 ? h - 2 : h + 1; }
  static Index prev(Index h) { return h % 3 == 0 ? h + 2 : h - 1; }
  Index twin(Index h) const { return twin_[h]; }
  Index from(Index h) const { return triangles_[h / 3][h % 3]; }
  Index to(Index h) const { return from(next(h)); }
  bool isBoundary(Index h) const { return twin_[h] == kNone && !nonManifoldEdge_[h]; }
  bool isNonManifoldEdge(Index h) const { return nonManifoldEdge_[h] != 0; }

  /// An outgoing half-edge of v: for a boundary vertex, the one on the boundary, so that turning
  /// counter-clockwise from it visits the whole fan; kNone for a vertex no triangle uses.
  Index vertexHalfEdge(Index v) const { return vertexHalfEdge_[v]; }
  bool isManifoldVertex(Index v) const { return vertexFlags_[v] & kManifold; }
  bool isBoundaryVertex(Index v) const { return vertexFlags_[v] & kBoundary; }

  /// Calls f(h) for the outgoing half-edges of v in counter-clockwise order (one fan), h = v -> to(h).
  /// On a boundary vertex the last neighbour, reached only through the incoming boundary
  /// half-edge, is visited as well by forEachNeighbour.
  template <class F> void forEachOutgoing(Index v, F&& f) const {
    const Index start = vertexHalfEdge_[v];
    if (start == kNone) return;
    Index h = start;
    do {
      f(h);
      h = twin_[prev(h)];
    } while (h != kNone && h != start);
  }

  /// Calls f(neighbour) for the one-ring of v in counter-clockwise order, boundary vertices included.
  template <class F> void forEachNeighbour(Index v, F&& f) const {
    const Index start = vertexHalfEdge_[v];
    if (start == kNone) return;
    Index h = start;
    for (;;) {
      f(to(h));
      const Index p = prev(h);
      const Index t = twin_[p];
      if (t == kNone) {
        f(from(p)); // the far end of the incoming boundary half-edge
        return;
      }
      if (t == start) return;
      h = t;
    }
  }

  // Counts for `nprt info`.
  std::size_t edgeCount() const { return edgeCount_; }
  std::size_t boundaryEdgeCount() const { return boundaryEdges_; }
  std::size_t boundaryLoopCount() const { return boundaryLoops_; }
  std::size_t nonManifoldEdgeCount() const { return nonManifoldEdges_; }
  std::size_t nonManifoldVertexCount() const { return nonManifoldVertices_; }
  std::size_t componentCount() const { return components_; }
  std::size_t isolatedVertexCount() const { return isolatedVertices_; }

private:
  // The constructor's steps, in order.
  void twinEdges();       ///< twins, non-manifold flags, edge and boundary-edge counts
  void findFans();        ///< each vertex's start half-edge, its flags, the vertex counts
  void countComponents(); ///< components (through shared vertices) and boundary loops

  static constexpr std::uint8_t kManifold = 1, kBoundary = 2;
  std::vector<Triangle> triangles_; // a copy: the structure must not outlive a caller's array
  std::vector<Index> twin_;
  std::vector<std::uint8_t> nonManifoldEdge_; // per half-edge
  std::vector<Index> vertexHalfEdge_;
  std::vector<std::uint8_t> vertexFlags_;
  std::size_t edgeCount_ = 0, boundaryEdges_ = 0, boundaryLoops_ = 0, nonManifoldEdges_ = 0, nonManifoldVertices_ = 0,
              components_ = 0, isolatedVertices_ = 0;
};

} // namespace nprt::preprocess
