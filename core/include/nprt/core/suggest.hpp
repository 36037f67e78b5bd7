#pragma once
// "Did you mean ...?" for a mistyped name, as git and cargo answer one: the known name nearest
// to it by optimal-string-alignment distance (Levenshtein plus adjacent transpositions, so
// "stlye" is one edit from "style"), offered only when it is close: at most a third of the
// longer name's length, and at least 1, edits away; or a name that the given one begins
// ("taubin" for "taubin1995"), at least three characters of it.

#include <algorithm>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace nprt {

/// Edits (insert, delete, substitute, swap two neighbours) from a to b.
inline std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1])});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

/// The candidate nearest to `given`, or "" when none is close enough (ties: the first listed).
template <class Names> std::string nearestName(std::string_view given, const Names& candidates) {
  if (given.size() >= 3)
    for (const auto& c : candidates)
      if (std::string_view(c).substr(0, given.size()) == given && std::string_view(c) != given) return std::string(c);
  std::string best;
  std::size_t bestDistance = ~std::size_t{0};
  for (const auto& c : candidates) {
    const std::string_view name(c);
    if (name == given) continue; // itself: nothing to suggest
    const std::size_t d = editDistance(given, name);
    const std::size_t limit = std::max<std::size_t>(1, std::max(given.size(), name.size()) / 3);
    if (d <= limit && d < bestDistance) best = std::string(name), bestDistance = d;
  }
  return best;
}

/// "; did you mean 'x'?" for the nearest candidate, or "".
template <class Names> std::string didYouMean(std::string_view given, const Names& candidates) {
  const std::string n = nearestName(given, candidates);
  return n.empty() ? std::string() : "; did you mean '" + n + "'?";
}

} // namespace nprt
