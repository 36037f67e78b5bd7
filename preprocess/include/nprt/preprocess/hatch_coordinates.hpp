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

/// The tonal art map's coordinate sets, made so that the barycentric blend of a face's three sets
/// (styles.glsl, tamFragment) draws each stroke once and continues it across edges:
///  - frames combed: T1 is a line, T1 and -T1 the same stroke direction, so each vertex's
///    (T1, T2) is negated where that aligns it with the vertex it was reached from in a
///    breadth-first search (a half-turn of the texture, whose strokes are symmetric); edges whose
///    combed T1 still disagree (around the line field's singularities) take no part below;
///  - one parametrisation modulo whole tiles: each edge asks for the difference
///    scale (R_a + R_b) / 2 (b - a) (the report's projection, averaged over its two ends); a
///    stripe pattern for s and one for t (Knoppel, Crane, Pinkall and Schroder 2015) give every
///    vertex phases (s, t) that honour those requests as well as any modulo a tile can (the
///    smallest eigenvector of their connection Laplacian, by inverse iteration with at most
///    `iterations` conjugate-gradient steps a solve);
///  - one chart per face: where its edges agree and its phase differences are close to what
///    they ask, the face's three sets are all the same chart, the corners' phases unwrapped by
///    whole tiles from corner 0, so that it continues its neighbours' modulo a tile; elsewhere
///    (comb seams, a pattern's zeros) set a is scale R_a (v - a) plus a's phases, blended.
/// Each connected component's search starts at a seeded phase in [0, 1)^2, so no set starts at
/// (0, 0) and the tone does not depend on the seed (SplitMix64, two draws per component).
std::vector<FaceHatch> seamlessHatchCoordinates(const std::vector<glm::vec3>& positions,
                                                const std::vector<Triangle>& triangles,
                                                const std::vector<glm::vec3>& normals, const std::vector<glm::vec3>& t1,
                                                const std::vector<glm::vec3>& t2, float scale, std::uint64_t seed,
                                                int iterations = 100);

} // namespace nprt::preprocess
