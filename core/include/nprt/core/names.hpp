#pragma once
// Enums that users name (on the command line, in Python's keywords, in a manifest): parsed once
// at the edge into the enum and printed back by name, so that the code between compares values,
// never strings. An enum E is named by a function found by argument-dependent lookup,
// `constexpr std::array<std::string_view, N> namesOf(E)`, the names in the order of E's values
// 0, 1, ..., N - 1.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace nprt {

/// The name of `e`.
template <class E> constexpr std::string_view nameOf(E e) { return namesOf(E{})[static_cast<std::size_t>(e)]; }

/// The enum value named `name`, if one is.
template <class E> constexpr std::optional<E> fromName(std::string_view name) {
  const auto names = namesOf(E{});
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<E>(i);
  return std::nullopt;
}

/// Every name, in order (for a validator's list and a help text).
template <class E> std::vector<std::string> allNames() {
  std::vector<std::string> out;
  for (const std::string_view n : namesOf(E{})) out.emplace_back(n);
  return out;
}

} // namespace nprt
