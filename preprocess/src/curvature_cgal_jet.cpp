// CGAL's jet fitting as an estimator under our conventions: the peer of the benchmark, called,
// not reimplemented (Cazals & Pouget 2003, "Estimating Differential Quantities Using Polynomial
// Fitting of Osculating Jets"; CGAL 5.5 Jet_fitting_3). Per vertex the point range is the vertex
// first (CGAL takes the first point as the origin of the fit) and then its k-ring. CGAL orients
// its Monge form by comply_wrt_given_normal(n); with our outward n it reports a convex surface
// as negative (its normal points to the concave side of z = f(x, y) for k > 0), so ours are
// k1 = -kmin, T1 = its minimal direction and k2 = -kmax. The normal of the estimate is the
// jet's (so are T1 and T2): projecting CGAL's directions into the tangent plane of our vertex
// normal would add that normal's error (0.1-0.3 degrees on a jittered torus) to every T1.

#include "nprt/core/parallel.hpp"
#include "nprt/preprocess/curvature.hpp"

#include "k_ring.hpp"
#include "nprt/core/error.hpp"

#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Simple_cartesian.h>
#include <glm/glm.hpp>

#include <string>

namespace nprt::preprocess {

Curvature cgalJetFitting(MeshGeometry& g, int degree, int rings, NormalWeighting weighting) {
  const std::vector<glm::vec3>& positions = g.positions();
  const std::vector<Triangle>& triangles = g.triangles();
  if (degree < 2 || degree > 4) throw Error("expected a jet degree in 2..4, found " + std::to_string(degree));
  using Kernel = CGAL::Simple_cartesian<double>;
  using Fitting = CGAL::Monge_via_jet_fitting<Kernel>;
  const std::size_t nv = g.vertexCount();
  Curvature c = unestimated(g, weighting);
  const VertexTriangles& vt = g.vertexTriangles();
  // CGAL's precondition (checked here: CGAL's own checks are off in a release build).
  const std::size_t needed = static_cast<std::size_t>((degree + 1) * (degree + 2) / 2);
  parallel::PerThread<KRing> perThread;
  parallel::forRange<std::size_t>(0, nv, 64, [&](const auto& range) {
    KRing& kring = perThread.local();
    std::vector<Kernel::Point_3> points;
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      const std::vector<Index>& ring = kring.find(vt, triangles, static_cast<Index>(i), rings);
      if (ring.size() + 1 < needed) continue;
      points.clear();
      auto point = [&](Index v) { return Kernel::Point_3(positions[v].x, positions[v].y, positions[v].z); };
      points.push_back(point(static_cast<Index>(i)));
      for (Index w : ring) points.push_back(point(w));
      Fitting fitting;
      Fitting::Monge_form monge = fitting(points.begin(), points.end(), static_cast<std::size_t>(degree), 2);
      const glm::dvec3 n(c.normal[i]);
      monge.comply_wrt_given_normal(Kernel::Vector_3(n.x, n.y, n.z));
      // The jet's own normal and directions (orthonormal, CGAL's): the frame of this estimate.
      const Kernel::Vector_3 jn = monge.normal_direction(), dmin = monge.minimal_principal_direction();
      storeEstimate(c, i, -monge.principal_curvatures(1), -monge.principal_curvatures(0),
                    glm::dvec3(dmin.x(), dmin.y(), dmin.z()), glm::normalize(glm::vec3(jn.x(), jn.y(), jn.z())));
    }
  });
  return c;
}

} // namespace nprt::preprocess
