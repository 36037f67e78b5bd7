// Cohen-Steiner & Morvan 2003, "Restricted Delaunay Triangulations and Normal Cycle" (SoCG): the
// curvature measure of a region B of a polyhedral surface is the tensor
//   T(B) = sum over edges e of beta(e) |e n B| e_hat e_hat^T,
// beta(e) the signed angle between the normals of the two faces of e (convex positive) and
// e_hat its unit direction; T / area(B) estimates the second fundamental form with the roles of
// the directions swapped: an edge bent by beta curves the surface across it, so the eigenvector
// of the largest eigenvalue lambda1 is the direction of *least* curvature and k1 = lambda1 runs
// along the tangent direction orthogonal to it. B is the disk of triangles around the vertex
// (`rings` = 1: its one-ring): an edge between two triangles of B counts fully, a rim edge half.
// A boundary edge has no second face: beta = 0.

#include "nprt/core/parallel.hpp"
#include "nprt/preprocess/curvature.hpp"

#include "k_ring.hpp"
#include "nprt/preprocess/symmetric2.hpp"

#include <glm/glm.hpp>

#include <cmath>

namespace nprt::preprocess {

Curvature normalCycle(MeshGeometry& g, int rings, NormalWeighting weighting) {
  using V3 = glm::dvec3;
  const std::vector<glm::vec3>& positions = g.positions();
  const std::vector<Triangle>& triangles = g.triangles();
  const std::size_t nv = g.vertexCount(), nf = g.faceCount();
  Curvature c = unestimated(g, weighting);
  const VertexTriangles& vt = g.vertexTriangles();
  const Connectivity& mesh = g.connectivity();
  const std::vector<double>& area = g.faceAreas();
  const std::vector<V3>& normal = g.faceNormals();
  auto p = [&](Index v) { return V3(positions[v]); };

  // Per half-edge: beta(e) |e| / 2 (each of the edge's two sides carries half of it) and the unit
  // direction.
  std::vector<double> halfWeight(3 * nf);
  std::vector<V3> direction(3 * nf);
  parallel::forEach(Index{0}, static_cast<Index>(3 * nf), [&](Index h) {
    const V3 e = p(mesh.to(h)) - p(mesh.from(h));
    const double len = glm::length(e);
    direction[h] = len > 0 ? e / len : V3(0);
    const Index t = mesh.twin(h);
    if (t == Connectivity::kNone || len == 0) return;
    const V3 a = normal[Connectivity::face(h)], b = normal[Connectivity::face(t)];
    const double beta = angleBetween(a, b);
    // Convex when the twin's far corner lies below this face's plane.
    const Index far = mesh.from(Connectivity::prev(t));
    const double sign = glm::dot(a, p(far) - p(mesh.from(h))) <= 0 ? 1.0 : -1.0;
    halfWeight[h] = sign * beta * len / 2;
  });

  struct Scratch {
    KRing kring;
    std::vector<std::uint32_t> faceStamp;
    std::uint32_t stamp = 0;
  };
  parallel::PerThread<Scratch> perThread;
  parallel::forRange<std::size_t>(0, nv, 256, [&](const auto& range) {
    Scratch& s = perThread.local();
    if (s.faceStamp.size() != nf) s.faceStamp.assign(nf, 0);
    std::vector<Index> centre(1);
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      // The disk: the triangles around the vertices within rings - 1 edges of i.
      centre[0] = static_cast<Index>(i);
      const std::vector<Index>& inner = rings > 1 ? s.kring.find(vt, triangles, centre[0], rings - 1) : centre;
      ++s.stamp;
      double T[3][3] = {}, A = 0;
      auto addFacesOf = [&](Index v) {
        for (Index k = vt.offsets[v]; k < vt.offsets[v + 1]; ++k) {
          const Index f = vt.items[k];
          if (s.faceStamp[f] == s.stamp) continue;
          s.faceStamp[f] = s.stamp;
          A += area[f];
          for (Index h = 3 * f; h < 3 * f + 3; ++h)
            for (int r = 0; r < 3; ++r)
              for (int q = 0; q < 3; ++q) T[r][q] += halfWeight[h] * direction[h][r] * direction[h][q];
        }
      };
      addFacesOf(centre[0]);
      if (rings > 1)
        for (Index v : inner) addFacesOf(v);
      if (!(A > 0)) continue;
      // Restricted to the tangent plane of the vertex normal, in the default frame (a, b).
      const V3 n(c.normal[i]), a(c.t1[i]), b(c.t2[i]);
      auto form = [&](const V3& x, const V3& y) {
        double sum = 0;
        for (int r = 0; r < 3; ++r)
          for (int q = 0; q < 3; ++q) sum += x[r] * T[r][q] * y[q];
        return sum / A;
      };
      const double m11 = form(a, a), m12 = form(a, b), m22 = form(b, b);
      const Symmetric2Eigen eig = symmetricEigen2(m11, m12, m22); // e1: the least-curved direction
      const V3 least = eig.e1.x * a + eig.e1.y * b;
      storeEstimate(c, i, eig.l1, eig.l2, glm::cross(n, least)); // T1 orthogonal to the least-curved edge direction
    }
  });
  return c;
}

} // namespace nprt::preprocess
