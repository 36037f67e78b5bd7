#include "nprt/preprocess/chains.hpp"

#include <algorithm>
#include <cstdint>
#include <tuple>

namespace nprt::preprocess {

std::vector<Polyline> chainSegments(const LineSegments& s) {
  const std::size_t n = s.size();
  // Segment ends (2 seg + end) grouped by (type, key); a group of exactly two is a joint.
  std::vector<std::size_t> order(2 * n);
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto keyOf = [&](std::size_t e) { return std::make_tuple(s.types[e / 2], s.ends[e / 2][e % 2], e); };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return keyOf(a) < keyOf(b); });
  constexpr std::size_t kNone = ~std::size_t{0};
  std::vector<std::size_t> partner(2 * n, kNone);
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i + 1;
    while (j < order.size() && s.types[order[j] / 2] == s.types[order[i] / 2] &&
           s.ends[order[j] / 2][order[j] % 2] == s.ends[order[i] / 2][order[i] % 2])
      ++j;
    if (j - i == 2 && order[i] / 2 != order[i + 1] / 2)
      partner[order[i]] = order[i + 1], partner[order[i + 1]] = order[i];
    i = j;
  }

  std::vector<Polyline> out;
  std::vector<std::uint8_t> used(n, 0);
  // Walks from segment `seg` entered at end `in`; returns the end it stopped at without a partner
  // to follow (kNone: it ran into a used segment).
  auto walk = [&](std::size_t seg, int in, Polyline& line) {
    line.points.push_back(s.points[2 * seg + in]);
    for (;;) {
      used[seg] = 1;
      line.segments.push_back(seg);
      const int exit = 1 - in;
      line.points.push_back(s.points[2 * seg + exit]); // the next segment's entry is this point
      const std::size_t next = partner[2 * seg + exit];
      if (next == kNone || used[next / 2]) return next;
      seg = next / 2, in = static_cast<int>(next % 2);
    }
  };
  for (std::size_t seg = 0; seg < n; ++seg) {
    if (used[seg]) continue;
    int start = -1;
    if (partner[2 * seg] == kNone)
      start = 0;
    else if (partner[2 * seg + 1] == kNone)
      start = 1;
    if (start < 0) continue; // inside a chain (or a loop): reached from its end, or in the second pass
    Polyline line;
    line.type = s.types[seg];
    walk(seg, start, line);
    out.push_back(std::move(line));
  }
  for (std::size_t seg = 0; seg < n; ++seg) {
    if (used[seg]) continue;
    Polyline line;
    line.type = s.types[seg];
    const std::size_t stop = walk(seg, 0, line);
    line.closed = stop == 2 * seg; // came back to where it started
    if (line.closed) line.points.pop_back();
    out.push_back(std::move(line));
  }
  return out;
}

} // namespace nprt::preprocess
