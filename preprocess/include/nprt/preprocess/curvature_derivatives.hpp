#pragma once
// The derivatives of curvature per vertex, Rusinkiewicz 2004 ("Estimating Curvatures and Their
// Derivatives on Triangle Meshes", section 4): the third-order tensor C = nabla II, symmetric by
// the Codazzi equations, so four numbers in a tangent frame. Per face, C is the least-squares fit
// to the differences of the vertices' second fundamental forms along its three edges
// (II_j - II_i = C(e_ij), nine equations in four unknowns); per vertex, the faces' tensors are
// rotated into its (T1, T2) frame and averaged with its mixed Voronoi areas, as the curvature
// itself is. Suggestive contours (the radial curvature's derivative) and ridges and valleys (the
// principal curvature's derivative along its own direction) read them (lines.hpp).

#include "nprt/preprocess/curvature.hpp"
#include "nprt/preprocess/geometry.hpp"

#include <array>
#include <vector>

namespace nprt::preprocess {

/// Per vertex, C in the vertex's (T1, T2) frame of `curvature`:
///   [0] = C(T1, T1, T1) = dk1/dT1,  [1] = C(T1, T1, T2) = dk1/dT2,
///   [2] = C(T1, T2, T2) = dk2/dT1,  [3] = C(T2, T2, T2) = dk2/dT2
/// (the derivatives of the principal curvatures along the principal directions, in 1/length^2;
/// their signs follow T1 and T2). Zero at a vertex whose faces give no fit, or that is invalid.
std::vector<std::array<float, 4>> curvatureDerivatives(MeshGeometry& geometry, const Curvature& curvature);

} // namespace nprt::preprocess
