#include "nprt/preprocess/connectivity.hpp"

#include <algorithm>
#include <numeric>

namespace nprt::preprocess {

namespace {
struct UnionFind {
  std::vector<Index> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), Index{0}); }
  Index find(Index x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(Index a, Index b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};
} // namespace

Connectivity::Connectivity(std::size_t vertexCount, const std::vector<Triangle>& triangles)
    : triangles_(triangles), twin_(3 * triangles.size(), kNone), nonManifoldEdge_(3 * triangles.size(), 0),
      vertexHalfEdge_(vertexCount, kNone), vertexFlags_(vertexCount, 0) {
  twinEdges();
  findFans();
  countComponents();
}

void Connectivity::twinEdges() {
  const auto nh = static_cast<Index>(twin_.size());
  const std::size_t vertexCount = vertexHalfEdge_.size();
  // Group half-edges by undirected edge, in the order (min, max, h): a counting sort by the
  // smaller end vertex, then a sort of each vertex's few half-edges by the larger end (a full
  // std::sort of all the keys took half of Meyer's and the normal cycle's time on the horse).
  struct Key {
    std::uint64_t edge;
    Index h;
  };
  std::vector<Index> start(vertexCount + 1, 0);
  for (Index h = 0; h < nh; ++h) ++start[std::min(from(h), to(h)) + 1];
  for (std::size_t v = 0; v < vertexCount; ++v) start[v + 1] += start[v];
  std::vector<Key> keys(nh);
  {
    std::vector<Index> fill(start.begin(), start.end() - 1);
    for (Index h = 0; h < nh; ++h) { // increasing h within each bucket
      const Index a = from(h), b = to(h);
      keys[fill[std::min(a, b)]++] = {(std::uint64_t{std::min(a, b)} << 32) | std::max(a, b), h};
    }
  }
  for (std::size_t v = 0; v < vertexCount; ++v)
    std::stable_sort(keys.begin() + start[v], keys.begin() + start[v + 1],
                     [](const Key& x, const Key& y) { return x.edge < y.edge; });
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    while (j < keys.size() && keys[j].edge == keys[i].edge) ++j;
    ++edgeCount_;
    const std::size_t n = j - i;
    if (n == 1) {
      ++boundaryEdges_;
    } else if (n == 2 && from(keys[i].h) == to(keys[i + 1].h)) {
      twin_[keys[i].h] = keys[i + 1].h;
      twin_[keys[i + 1].h] = keys[i].h;
    } else {
      ++nonManifoldEdges_;
      for (std::size_t k = i; k < j; ++k) nonManifoldEdge_[keys[k].h] = 1;
    }
    i = j;
  }
}

void Connectivity::findFans() {
  const auto nh = static_cast<Index>(twin_.size());
  const std::size_t vertexCount = vertexHalfEdge_.size();
  // Fans: corners of a vertex joined through twinned edges. Corner of h's origin is h itself.
  UnionFind corners(nh);
  for (Index h = 0; h < nh; ++h) {
    const Index t = twin_[h];
    if (t != kNone && h < t) {
      corners.unite(h, next(t)); // origin of h == origin of next(t)
      corners.unite(next(h), t); // origin of t == origin of next(h)
    }
  }
  std::vector<Index> fanRoot(vertexCount, kNone);
  std::vector<std::uint8_t> manyFans(vertexCount, 0), touchesBad(vertexCount, 0);
  for (Index h = 0; h < nh; ++h) {
    const Index v = from(h), r = corners.find(h);
    if (fanRoot[v] == kNone)
      fanRoot[v] = r;
    else if (fanRoot[v] != r)
      manyFans[v] = 1;
    if (nonManifoldEdge_[h]) touchesBad[v] = touchesBad[to(h)] = 1;
  }
  // The start half-edge of each vertex: in the fan of its first corner, on the boundary if the fan
  // has one (the outgoing half-edge without a twin).
  for (Index h = 0; h < nh; ++h) {
    const Index v = from(h);
    if (corners.find(h) != fanRoot[v]) continue;
    if (vertexHalfEdge_[v] == kNone) vertexHalfEdge_[v] = h;
    if (twin_[h] == kNone && twin_[vertexHalfEdge_[v]] != kNone) vertexHalfEdge_[v] = h;
  }
  for (Index h = 0; h < nh; ++h)
    if (isBoundary(h)) vertexFlags_[from(h)] |= kBoundary, vertexFlags_[to(h)] |= kBoundary;
  for (std::size_t v = 0; v < vertexCount; ++v) {
    if (vertexHalfEdge_[v] == kNone) {
      ++isolatedVertices_;
      continue;
    }
    if (manyFans[v] || touchesBad[v])
      ++nonManifoldVertices_;
    else
      vertexFlags_[v] |= kManifold;
  }
}

void Connectivity::countComponents() {
  const auto nh = static_cast<Index>(twin_.size());
  const std::size_t vertexCount = vertexHalfEdge_.size();
  // Components (through shared vertices) and boundary loops (through boundary edges).
  UnionFind verts(vertexCount), loops(vertexCount);
  for (Index h = 0; h < nh; ++h) {
    verts.unite(from(h), to(h));
    if (isBoundary(h)) loops.unite(from(h), to(h));
  }
  for (Index v = 0; v < vertexCount; ++v) {
    if (vertexHalfEdge_[v] != kNone && verts.find(v) == v) ++components_;
    if ((vertexFlags_[v] & kBoundary) && loops.find(v) == v) ++boundaryLoops_;
  }
}

} // namespace nprt::preprocess
