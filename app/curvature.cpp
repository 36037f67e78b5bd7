// `nprt curvature`: principal curvatures and directions per vertex, in the mesh's own coordinates.

#include "commands.hpp"
#include "image_io.hpp"

#include "nprt/preprocess/curvature.hpp"
#include "nprt/preprocess/mesh_io.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>

namespace nprt::app {

int runCurvature(const CurvatureOptions& o) {
  const auto path = preprocess::resolveMesh(o.mesh);
  const preprocess::Mesh mesh = preprocess::readMesh(path);
  const preprocess::EstimatorOptions e = estimatorOptions(o.estimator);
  const preprocess::Curvature c = preprocess::estimateCurvature(o.estimator.name, mesh.positions, mesh.triangles, e);
  std::string csv = "vertex,k1,k2,t1x,t1y,t1z,t2x,t2y,t2z,valid\n";
  char line[256];
  for (std::size_t v = 0; v < c.k1.size(); ++v) {
    std::snprintf(line, sizeof line, "%zu,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d\n", v, c.k1[v], c.k2[v], c.t1[v].x,
                  c.t1[v].y, c.t1[v].z, c.t2[v].x, c.t2[v].y, c.t2[v].z, c.valid[v] ? 1 : 0);
    csv += line;
  }
  writeText(o.out, csv);
  const auto invalid = std::count(c.valid.begin(), c.valid.end(), std::uint8_t{0});
  if (invalid > 0)
    std::cerr << "nprt: " << invalid << " of " << c.k1.size()
              << " vertices not estimated (valid = 0: too few neighbours for the fit, or a degenerate one-ring)\n";
  std::cerr << "nprt: curvature of " << path.string() << " (" << c.k1.size() << " vertices), " << o.estimator.name
            << ", " << preprocess::normalWeightingName(e.normals) << " normals -> " << o.out << '\n';
  return 0;
}

} // namespace nprt::app
