#include "triangulate.hpp"

#include "nprt/core/error.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace nprt::surfaces {

using namespace preprocess;

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;

struct Copy { // which point, shifted by how many periods
  Index point;
  int sx, sy;
};
} // namespace

std::vector<Triangle> delaunayPlane(const std::vector<glm::dvec2>& points, double periodX, double periodY) {
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<Copy, K>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb>;
  using Delaunay = CGAL::Delaunay_triangulation_2<K, Tds>;
  // A periodic axis: the points and their copies one period either side, within a margin wide
  // enough that every triangle of the fundamental domain has all its copies' neighbours; of the
  // copies of a triangle, the one whose vertices' smallest shift is 0 on each axis is kept
  // (integer shifts: exactly one copy, no rounding of centroids).
  const double n = static_cast<double>(std::max<std::size_t>(points.size(), 1));
  const double spacing = std::sqrt((periodX > 0 ? periodX : 1) * (periodY > 0 ? periodY : 1) / n);
  const double mx = periodX > 0 ? std::min(periodX / 2, 8 * spacing) : 0;
  const double my = periodY > 0 ? std::min(periodY / 2, 8 * spacing) : 0;
  std::vector<std::pair<K::Point_2, Copy>> sites;
  for (Index i = 0; i < points.size(); ++i)
    for (int sx = periodX > 0 ? -1 : 0; sx <= (periodX > 0 ? 1 : 0); ++sx)
      for (int sy = periodY > 0 ? -1 : 0; sy <= (periodY > 0 ? 1 : 0); ++sy) {
        const double x = points[i].x + sx * periodX, y = points[i].y + sy * periodY;
        if (periodX > 0 && (x < -mx || x >= periodX + mx)) continue;
        if (periodY > 0 && (y < -my || y >= periodY + my)) continue;
        sites.push_back({K::Point_2(x, y), Copy{i, sx, sy}});
      }
  const Delaunay dt(sites.begin(), sites.end());
  std::vector<Triangle> triangles;
  for (auto f : dt.finite_face_handles()) {
    const Copy a = f->vertex(0)->info(), b = f->vertex(1)->info(), c = f->vertex(2)->info();
    if (std::min({a.sx, b.sx, c.sx}) != 0 || std::min({a.sy, b.sy, c.sy}) != 0) continue;
    triangles.push_back({a.point, b.point, c.point}); // CGAL's faces are counter-clockwise
  }
  return triangles;
}

std::vector<Triangle> sphereHull(const std::vector<glm::dvec3>& points) {
  std::map<K::Point_3, Index> index;
  std::vector<K::Point_3> p;
  for (Index i = 0; i < points.size(); ++i) {
    p.emplace_back(points[i].x, points[i].y, points[i].z);
    index.emplace(p.back(), i);
  }
  CGAL::Surface_mesh<K::Point_3> hull;
  CGAL::convex_hull_3(p.begin(), p.end(), hull);
  std::vector<Triangle> triangles;
  for (auto f : hull.faces()) {
    Triangle t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(hull.halfedge(f), hull)) {
      if (k == 3) throw Error("expected a triangulated convex hull");
      t[k++] = index.at(hull.point(v));
    }
    if (k != 3) throw Error("expected a triangulated convex hull");
    // CGAL's hull faces are counter-clockwise seen from outside, but their order and which corner
    // comes first vary from run to run: the smallest index first (the same turn), the faces
    // sorted, make the mesh, and every sum over it, the same on every run.
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    triangles.push_back(t);
  }
  std::sort(triangles.begin(), triangles.end());
  return triangles;
}

} // namespace nprt::surfaces
