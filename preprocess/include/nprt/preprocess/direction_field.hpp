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

namespace nprt::preprocess {

/// The smoothest line field aligned with the principal directions (Knoppel, Crane, Pinkall and
/// Schroder, "Globally Optimal Direction Fields", SIGGRAPH 2013, section 5's smoothest field
/// under a data term): u, the doubled angle per vertex in its own estimate's frame (so the
/// estimate is u = 1), minimises
///   sum over edges ij of w_ij |u_i - r_ij u_j|^2  +  lambda sum over vertices of a_i m_i |u_i - 1|^2
/// with w_ij the cotangent weights (clamped at 0), r_ij = e^{2i(alpha_i - alpha_j)} the discrete
/// Levi-Civita transport (alpha_i: the edge's angle in vertex i's tangent frame, so transport
/// keeps a direction's angle to the edge and r_ji = conj(r_ij)), m_i the vertex area, a_i the
/// anisotropy |k1 - k2| over its mean (0 where the estimate is invalid), lambda = 1 / length^2.
/// One sparse Hermitian solve (conjugate gradients in its real form, to a relative residual of
/// 1e-4, from the estimate): the minimiser of the energy that smoothPrincipalDirections descends locally, so its
/// swirls are those the data ask for, not the iteration's. `length` is in the mesh's units; the
/// default, 5% of the unit sphere, leaves the horse 54 singular faces (the 20 local steps: 197;
/// nprt_bench_field, docs/hatching-field.md). Replaces c.t1 and c.t2; k1, k2 and the normals stay.
void globalPrincipalDirections(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                               Curvature& c, float length = 0.05F);

/// The faces around which the line field t1 (per vertex) turns: its three directions projected
/// into the face's plane, their doubled angles' wrapped differences summed around it; a face is
/// singular where the sum is not 0 (an index of +-1/2, +-1, ...). The swirls' count.
std::size_t singularFaces(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                          const std::vector<glm::vec3>& t1);

} // namespace nprt::preprocess
