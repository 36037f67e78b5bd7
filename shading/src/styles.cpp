#include "nprt/shading/styles.hpp"

#include "nprt/core/error.hpp"
#include "nprt/core/suggest.hpp"

#include <string>
#include <vector>

namespace nprt::shading {

namespace {
#define NPRT_STYLE_INFO(e, name, varyings, vertex, fragment, flags)                                                    \
  StyleInfo{Style::e, name, #varyings, #vertex, #fragment, flags},
constexpr StyleInfo kStyles[] = {NPRT_STYLES(NPRT_STYLE_INFO)};
#undef NPRT_STYLE_INFO
} // namespace

std::span<const StyleInfo> styles() { return kStyles; }

const StyleInfo& styleInfo(Style s) { return kStyles[static_cast<std::size_t>(s)]; }

std::string_view styleName(Style s) { return styleInfo(s).name; }

std::string styleList() {
  std::string list;
  for (const StyleInfo& s : kStyles) list.append(list.empty() ? "" : " | ").append(s.name);
  return list;
}

Style parseStyle(std::string_view name) {
  for (const StyleInfo& s : kStyles)
    if (s.name == name) return s.style;
  std::vector<std::string_view> names;
  for (const StyleInfo& s : kStyles) names.push_back(s.name);
  throw UsageError("expected a style " + styleList() + ", found '" + std::string(name) + "'" + didYouMean(name, names));
}

} // namespace nprt::shading
