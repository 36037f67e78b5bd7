#pragma once
// CLI11 validators that answer a mistyped value as git does: what was expected, what was found,
// and the nearest valid value ("did you mean ...?", core/suggest.hpp). A failed check is a usage
// error: exit status 2.

#include "nprt/core/suggest.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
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

} // namespace nprt::app
