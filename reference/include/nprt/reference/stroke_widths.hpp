#pragma once
// The stroke-width model of a line drawing (nprt lines --line-style): how wide each path is drawn.

#include "nprt/reference/line_drawing.hpp"

#include <array>
#include <string_view>
#include <vector>

namespace nprt::reference {

/// Every stroke as wide, nearer ones wider, or those over more curved surface wider.
enum class LineWidths { Uniform, Depth, Curvature };
constexpr std::array<std::string_view, 3> namesOf(LineWidths) { return {"uniform", "depth", "curvature"}; }

/// Path i's width: `width` for Uniform; by depth, the median path's mean eye distance over path
/// i's (nearer paths wider); by curvature, path i's curvature over the median's (more curved
/// wider); clamped to 0.5 .. 2 x `width`.
std::vector<float> strokeWidths(const LineDrawing& drawing, LineWidths widths, float width);

} // namespace nprt::reference
