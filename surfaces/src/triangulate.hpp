#pragma once
// Triangulations of random samples for the "irregular" test-surface family (surfaces.cpp), by
// CGAL (exact predicates): robust where a hand-written Delaunay would need care with ties.

#include "nprt/preprocess/mesh.hpp"

#include <glm/glm.hpp>

#include <vector>

namespace nprt::surfaces {

using preprocess::Triangle;

/// Delaunay triangulation of points in the plane, counter-clockwise. A period > 0 makes that
/// axis periodic ([0, period)): the triangulation then wraps around, as on a cylinder or torus.
std::vector<Triangle> delaunayPlane(const std::vector<glm::dvec2>& points, double periodX, double periodY);

/// The convex hull of points on a sphere (the sphere's Delaunay triangulation), wound outward.
std::vector<Triangle> sphereHull(const std::vector<glm::dvec3>& points);

} // namespace nprt::surfaces
