#pragma once
// Smoothing the principal-direction field as a line field (Hertzmann and Zorin, "Illustrating
// Smooth Surfaces", SIGGRAPH 2000, section 4: directions are smoothed where the curvature cannot
// define them, kept where it can). A principal direction is a line, not a vector: T1 and -T1 are
// the same, so each direction is represented by its doubled angle in its vertex's tangent frame,
// (cos 2 theta, sin 2 theta), in which T1 and -T1 coincide and a plain weighted average is the
// line field's average. Each Jacobi iteration sets a vertex's direction to the average of its
// own estimate, weighted by its anisotropy |k1 - k2| times its valence, and its one-ring's
// current directions (projected into its tangent plane, then doubled), each weighted by that
// neighbour's anisotropy: where |k1 - k2| is large a vertex keeps its direction, in umbilic
// regions (a sphere's, a plane's) it follows its neighbours. Deterministic: each iteration
// reads the previous one only.

#include "nprt/preprocess/curvature.hpp"
#include "nprt/preprocess/mesh.hpp"

#include <glm/vec3.hpp>

#include <vector>

namespace nprt::preprocess {

/// Replaces c.t1 and c.t2 (= normal x t1) by the smoothed field; k1, k2 and the normals stay.
/// Invalid vertices take their neighbours' direction with weight 0 of their own.
void smoothPrincipalDirections(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                               Curvature& c, int iterations = 20, float fidelity = 1.0F);

} // namespace nprt::preprocess
