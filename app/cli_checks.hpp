#pragma once
// CLI11 validators that answer a mistyped value as git does: what was expected, what was found,
// and the nearest valid value ("did you mean ...?", core/suggest.hpp). A failed check is a usage
// error: exit status 2.

#include "nprt/core/names.hpp"
#include "nprt/core/suggest.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <vector>

namespace nprt::app {

/// The value must be one of `names`; the help shows them as {a,b,c}, as CLI::IsMember does.
inline CLI::Validator oneOf(std::vector<std::string> names) {
  std::string shown = "{", listed;
  for (const std::string& n : names) {
    shown.append(shown.size() > 1 ? "," : "").append(n);
    listed.append(listed.empty() ? "" : ", ").append(n);
  }
  shown += "}";
  return CLI::Validator(
      [names, listed](std::string& value) -> std::string {
        if (std::find(names.begin(), names.end(), value) != names.end()) return {};
        return "expected one of " + listed + ", found '" + value + "'" + didYouMean(value, names);
      },
      shown);
}

/// An option naming a value of enum E (core/names.hpp): checked against E's names as oneOf does,
/// stored as the enum, its default shown by name.
template <class E>
CLI::Option* addNamedOption(CLI::App* cmd, const std::string& flag, E& value, const std::string& help) {
  return cmd
      ->add_option_function<std::string>(
          flag, [&value](const std::string& name) { value = *fromName<E>(name); }, help)
      ->check(oneOf(allNames<E>()))
      ->default_str(std::string(nameOf(value)));
}

/// A number, finite, in [lo, hi]. CLI::Range lets NaN through (every comparison with it is false)
/// and CLI11 reads "inf" and "1e39" into a float as infinity: each is refused here, with the value.
inline CLI::Validator finiteRange(double lo, double hi) {
  char shown[64];
  std::snprintf(shown, sizeof shown, "FINITE in [%g, %g]", lo, hi);
  return CLI::Validator(
      [lo, hi](std::string& value) -> std::string {
        double v = 0;
        const char* end = value.data() + value.size();
        const auto [p, ec] = std::from_chars(value.data(), end, v);
        char range[64];
        std::snprintf(range, sizeof range, "[%g, %g]", lo, hi);
        if (ec != std::errc() || p != end || !std::isfinite(v) || v < lo || v > hi)
          return std::string("expected a finite number in ") + range + ", found '" + value + "'";
        return {};
      },
      shown);
}

/// A whole number >= 0 written without a sign: CLI11 reads "-1" into an unsigned as 2^64 - 1.
inline CLI::Validator unsignedNumber() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        if (!value.empty() && value.find_first_not_of("0123456789") == std::string::npos) return {};
        return "expected a whole number >= 0, found '" + value + "'";
      },
      "UINT");
}

/// A path that is not empty (an empty --out would write nothing and exit 0).
inline CLI::Validator nonEmptyPath() {
  return CLI::Validator(
      [](std::string& value) -> std::string { return value.empty() ? "expected a path, found an empty string" : ""; },
      "PATH");
}

} // namespace nprt::app
