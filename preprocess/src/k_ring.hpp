#pragma once
// The k-ring of a vertex by breadth-first search over the triangles around each vertex, with a
// visit stamp per vertex so that one search costs the size of the ring, not O(V). One KRing per
// worker thread (parallel::PerThread).

#include "nprt/preprocess/curvature.hpp"

#include <cstdint>
#include <vector>

namespace nprt::preprocess {

class KRing {
public:
  /// The vertices within `rings` edges of v, v itself excluded, nearest rings first.
  const std::vector<Index>& find(const VertexTriangles& vt, const std::vector<Triangle>& triangles, Index v,
                                 int rings) {
    if (seen_.size() + 1 != vt.offsets.size()) seen_.assign(vt.offsets.size() - 1, 0);
    ++stamp_;
    ring_.clear();
    frontier_.assign(1, v);
    seen_[v] = stamp_;
    for (int k = 0; k < rings && !frontier_.empty(); ++k) {
      next_.clear();
      for (Index u : frontier_)
        for (Index t = vt.offsets[u]; t < vt.offsets[u + 1]; ++t)
          for (Index w : triangles[vt.items[t]])
            if (seen_[w] != stamp_) seen_[w] = stamp_, next_.push_back(w), ring_.push_back(w);
      frontier_.swap(next_);
    }
    return ring_;
  }
  /// Whether w was reached by the last find (v included).
  bool contains(Index w) const { return seen_[w] == stamp_; }

private:
  std::vector<std::uint32_t> seen_;
  std::uint32_t stamp_ = 0;
  std::vector<Index> ring_, frontier_, next_;
};

} // namespace nprt::preprocess
