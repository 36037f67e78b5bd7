#pragma once
// Every vertex's one-ring as compressed rows, each neighbour once, in increasing index order:
// neighbours of v are at[start[v] .. start[v + 1]). Degenerate edges (a == b) are left out.

#include "nprt/preprocess/mesh.hpp"

#include <algorithm>
#include <utility>
#include <vector>

namespace nprt::preprocess {

struct OneRings {
  std::vector<std::size_t> start;
  std::vector<Index> at;
  OneRings(std::size_t vertices, const std::vector<Triangle>& triangles) : start(vertices + 1, 0) {
    std::vector<std::pair<Index, Index>> edges;
    edges.reserve(6 * triangles.size());
    for (const Triangle& t : triangles)
      for (int k = 0; k < 3; ++k) {
        const Index a = t[k], b = t[(k + 1) % 3];
        if (a != b) edges.emplace_back(a, b), edges.emplace_back(b, a);
      }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    for (const auto& e : edges) ++start[e.first + 1];
    for (std::size_t v = 0; v < vertices; ++v) start[v + 1] += start[v];
    at.reserve(edges.size());
    for (const auto& e : edges) at.push_back(e.second);
  }
};

} // namespace nprt::preprocess
