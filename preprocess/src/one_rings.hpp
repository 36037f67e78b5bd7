#pragma once
// Every vertex's one-ring as compressed rows, each neighbour once, in increasing index order:
// neighbours of v are at[start[v] .. start[v + 1]). Degenerate edges (a == b) are left out.

#include "nprt/preprocess/mesh.hpp"

#include <algorithm>
#include <vector>

namespace nprt::preprocess {

struct OneRings {
  std::vector<std::size_t> start;
  std::vector<Index> at;
  OneRings(std::size_t vertices, const std::vector<Triangle>& triangles) : start(vertices + 1, 0) {
    // Each directed edge bucketed by its first vertex (a counting sort), then each bucket sorted
    // and its repeats dropped: a sort of a dozen entries a vertex instead of one of all 6 per face.
    std::vector<std::size_t> bucket(vertices + 1, 0);
    for (const Triangle& t : triangles)
      for (int k = 0; k < 3; ++k)
        if (const Index a = t[k], b = t[(k + 1) % 3]; a != b) ++bucket[a + 1], ++bucket[b + 1];
    for (std::size_t v = 0; v < vertices; ++v) bucket[v + 1] += bucket[v];
    std::vector<Index> all(bucket[vertices]);
    {
      std::vector<std::size_t> fill(bucket.begin(), bucket.end() - 1);
      for (const Triangle& t : triangles)
        for (int k = 0; k < 3; ++k)
          if (const Index a = t[k], b = t[(k + 1) % 3]; a != b) all[fill[a]++] = b, all[fill[b]++] = a;
    }
    at.reserve(all.size() / 2);
    for (std::size_t v = 0; v < vertices; ++v) {
      const auto first = all.begin() + static_cast<std::ptrdiff_t>(bucket[v]);
      const auto last = all.begin() + static_cast<std::ptrdiff_t>(bucket[v + 1]);
      std::sort(first, last);
      at.insert(at.end(), first, std::unique(first, last));
      start[v + 1] = at.size();
    }
  }
};

} // namespace nprt::preprocess
