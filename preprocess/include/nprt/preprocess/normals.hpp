#pragma once
// Per-vertex normals from the triangles around each vertex.
//  - Area:    sum of the face normals weighted by face area (the unnormalised cross products).
//  - Angle:   weighted by the corner angle (Thürmer & Wüthrich 1998).
//  - Max1999: weighted by sin(angle) / (|e1| |e2|), i.e. cross(e1, e2) / (|e1|^2 |e2|^2) (Max 1999,
//             "Weights for Computing Vertex Normals from Facet Normals"); exact for vertices of a sphere.
// A vertex whose weighted sum vanishes (unused, or only degenerate corners) falls back to the
// area-weighted normal, then to +z, so that no normal is ever NaN.

#include "nprt/preprocess/mesh.hpp"

#include <string_view>
#include <vector>

namespace nprt::preprocess {

enum class NormalWeighting { Area, Angle, Max1999 };

/// Parses "area", "angle" or "max1999"; throws nprt::Error otherwise.
NormalWeighting parseNormalWeighting(std::string_view name);
/// "area", "angle" or "max1999".
const char* normalWeightingName(NormalWeighting w);

/// #V unit normals of `positions` (#V) over `triangles` (#F), counter-clockwise = outward.
std::vector<glm::vec3> vertexNormals(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                                     NormalWeighting weighting);

} // namespace nprt::preprocess
