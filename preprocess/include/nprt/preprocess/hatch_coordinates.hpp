#pragma once
// Hatch texture coordinates by the report's equations (1)-(4): for each face and each of its
// corners a taken as the source, (s, t) = (0, 0) at a and, for every corner v,
//   v~ = (v - a) - ((v - a) . n_a) n_a            (projection onto the tangent plane at a)
//   (s, t) = scale (v~ . T1_a, v~ . T2_a)
// so each face carries three coordinate sets, one per source vertex, passed to the shaders as
// three varyings. `scale` is the number of texture repeats per unit length of the model.

#include "nprt/preprocess/mesh.hpp"

#include <glm/vec2.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace nprt::preprocess {

/// Per face: coordinate set s (source corner s) at corner c is element [3 c + s].
using FaceHatch = std::array<glm::vec2, 9>;

std::vector<FaceHatch> hatchCoordinates(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                                        const std::vector<glm::vec3>& normals, const std::vector<glm::vec3>& t1,
                                        const std::vector<glm::vec3>& t2, float scale);

/// The tonal art map's coordinate sets: the report's projection (above), with two changes that
/// make neighbouring vertices' sets agree, so that the barycentric blend of a face's three sets
/// (styles.glsl, tamFragment) continues strokes across edges and vertices:
///  - frames combed: T1 is a line, T1 and -T1 the same stroke direction, so each vertex's
///    (T1, T2) is negated where that aligns it with the vertex it was reached from in a
///    breadth-first search (a half-turn of the texture, whose strokes are symmetric);
///  - origins offset: set a is scale R_a (v - a) + o_a, the offsets o_a the least-squares
///    solution of o_b - o_a = scale (R_a + R_b) / 2 (b - a) over the mesh's edges (the two
///    parametrisations agree at the edge's midpoint), by conjugate gradients (at most
///    `iterations`) from the search tree's exact solution: the field's curl (what no offsets
///    can absorb) is spread evenly instead of piling up where the tree closes (on the horse at
///    scale 4, 200 iterations take the 90th percentile of the sets' disagreement across strokes
///    from 29 texels to 8.6 in 0.3 s; 2000 reach 8.3 in 2 s); edges whose
///    combed T1 still disagree (around
///    the line field's singularities) take no part. Each connected component's first vertex
///    is placed at a seeded offset in [0, 1)^2, so no set starts at (0, 0) and the tone does not
///    depend on the seed (SplitMix64, two draws per component).
std::vector<FaceHatch> seamlessHatchCoordinates(const std::vector<glm::vec3>& positions,
                                                const std::vector<Triangle>& triangles,
                                                const std::vector<glm::vec3>& normals, const std::vector<glm::vec3>& t1,
                                                const std::vector<glm::vec3>& t2, float scale, std::uint64_t seed,
                                                int iterations = 200);

} // namespace nprt::preprocess
