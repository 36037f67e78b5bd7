#pragma once
// The regular icosahedron on the unit sphere, subdivided `levels` times (each edge halved at its
// midpoint and the midpoint pushed out to the sphere; 10 4^levels + 2 vertices): the viewer's
// light marker and the regular mesh of the test sphere (surfaces). In double, so that the
// test sphere's jitter starts from the exact points.

#include "nprt/preprocess/mesh.hpp"

#include <glm/vec3.hpp>

#include <vector>

namespace nprt::preprocess {

struct Icosphere {
  std::vector<glm::dvec3> positions; ///< unit vectors
  std::vector<Triangle> triangles;   ///< counter-clockwise seen from outside
};
Icosphere icosphere(int levels);

} // namespace nprt::preprocess
