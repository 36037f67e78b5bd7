#include "nprt/shading/styles.hpp"

#include "nprt/core/error.hpp"

#include <string>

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
  throw Error("expected a style " + styleList() + ", found '" + std::string(name) + "'");
}

} // namespace nprt::shading
