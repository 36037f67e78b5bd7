#include "nprt/preprocess/icosphere.hpp"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace nprt::preprocess {

Icosphere icosphere(int levels) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<glm::dvec3> p = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                               {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Triangle> f = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                             {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (auto& q : p) q = glm::normalize(q);
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<Index, Index>, Index> mid;
    auto midpoint = [&](Index a, Index b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      p.push_back(glm::normalize(p[a] + p[b]));
      return mid[key] = static_cast<Index>(p.size() - 1);
    };
    std::vector<Triangle> g;
    for (const Triangle& tr : f) {
      const Index ab = midpoint(tr[0], tr[1]), bc = midpoint(tr[1], tr[2]), ca = midpoint(tr[2], tr[0]);
      g.insert(g.end(),
               {Triangle{tr[0], ab, ca}, Triangle{tr[1], bc, ab}, Triangle{tr[2], ca, bc}, Triangle{ab, bc, ca}});
    }
    f = std::move(g);
  }
  return {std::move(p), std::move(f)};
}

} // namespace nprt::preprocess
