#pragma once
// Chaining: segments joined into polylines where their ends share a key (lines.hpp) and no third
// segment of the type meets there, as Freestyle chains its view edges; a chain that comes back to
// its start is closed. A junction of three or more ends (a T or an X) ends every chain through it.

#include "nprt/preprocess/lines.hpp"

#include <glm/vec3.hpp>

#include <vector>

namespace nprt::preprocess {

struct Polyline {
  LineType type = LineType::Contour;
  std::vector<glm::vec3> points; ///< a closed one does not repeat its first point
  bool closed = false;
  std::vector<std::size_t> segments; ///< the segments chained, in order
};

/// Every segment in exactly one polyline; open chains first, in the order of their first segment,
/// then the loops: the same for the same segments.
std::vector<Polyline> chainSegments(const LineSegments& segments);

} // namespace nprt::preprocess
