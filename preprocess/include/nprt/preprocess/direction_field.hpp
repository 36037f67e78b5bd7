#pragma once
// Smoothing the principal-direction field as a line field (Hertzmann and Zorin, "Illustrating
// Smooth Surfaces", SIGGRAPH 2000, section 4: directions are smoothed where the curvature cannot
// define them, kept where it can). A principal direction is a line, not a vector: T1 and -T1 are
// the same, so each direction is represented by its doubled angle in its vertex's tangent frame,
// (cos 2 theta, sin 2 theta), in which T1 and -T1 coincide and a plain weighted average is the
// line field's average. Each Jacobi iteration sets a vertex's direction to the average of its
// own estimate (weight: its anisotropy |k1 - k2| times `fidelity`), its current direction and its
// one-ring's current directions (projected into its tangent plane, then doubled), each weighted
// by that vertex's anisotropy plus a tenth of the mean anisotropy (so that wide umbilic regions
// average among themselves): where |k1 - k2| is large a vertex keeps its direction, in umbilic
// regions (a sphere's, a plane's) it follows its neighbours. Deterministic: each iteration reads
// the previous one only. Defaults: 20 iterations, fidelity 0.25 (on the horse, 1.0 leaves the
// TAM's strokes' coherence over 17 px windows at 0.64 at the default distance, 0.25 at 0.68).

#include "nprt/preprocess/curvature.hpp"
#include "nprt/preprocess/mesh.hpp"

#include <glm/vec3.hpp>

#include <vector>

namespace nprt::preprocess {

/// Replaces c.t1 and c.t2 (= normal x t1) by the smoothed field; k1, k2 and the normals stay.
/// Invalid vertices take their neighbours' direction with weight 0 of their own.
void smoothPrincipalDirections(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                               Curvature& c, int iterations = 20, float fidelity = 0.25F);

} // namespace nprt::preprocess
