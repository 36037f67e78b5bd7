// Rusinkiewicz 2004, "Estimating Curvatures and Their Derivatives on Triangle Meshes" (3DPVT):
// per face, a least-squares fit of the second fundamental form II to the differences of the
// vertex normals along its three edges (II (e . u, e . v) = (dn . u, dn . v)); then each face's
// tensor is rotated into the frame of each of its vertices and averaged with the vertex's mixed
// Voronoi area in that face (Meyer et al. 2003) as the weight; the principal curvatures and
// directions are the eigen-decomposition of the averaged tensor. With outward normals dn = II dp
// makes convex positive.

#include "nprt/core/parallel.hpp"
#include "nprt/preprocess/curvature.hpp"

#include "nprt/preprocess/symmetric2.hpp"
#include "rotate_frame.hpp"

#include <glm/glm.hpp>

#include <cmath>

namespace nprt::preprocess {

namespace {
using V3 = glm::dvec3;
} // namespace

Curvature rusinkiewicz2004(MeshGeometry& g, NormalWeighting weighting) {
  const std::vector<glm::vec3>& positions = g.positions();
  const std::vector<Triangle>& triangles = g.triangles();
  const std::size_t nv = g.vertexCount(), nf = g.faceCount();
  Curvature c = unestimated(g, weighting);
  const std::vector<double>& mixedArea = g.cornerMixedAreas(); // the corner weights (geometry.hpp)

  // Per vertex frame: any orthonormal (u, v) with u x v = n (the default frame).
  std::vector<V3> pu(nv), pv(nv);
  for (std::size_t i = 0; i < nv; ++i) pu[i] = V3(c.t1[i]), pv[i] = V3(c.t2[i]);

  // Per face: II in the face frame (e0 direction, n x e0).
  struct FaceFit {
    V3 u, v;
    double ku = 0, kuv = 0, kv = 0;
    bool ok = false;
  };
  std::vector<FaceFit> fits(nf);
  parallel::forRange<std::size_t>(0, nf, 1024, [&](const auto& r) {
    for (std::size_t f = r.begin(); f != r.end(); ++f) {
      const Triangle& t = triangles[f];
      const V3 p[3] = {V3(positions[t[0]]), V3(positions[t[1]]), V3(positions[t[2]])};
      const V3 n[3] = {V3(c.normal[t[0]]), V3(c.normal[t[1]]), V3(c.normal[t[2]])};
      const V3 e[3] = {p[2] - p[1], p[0] - p[2], p[1] - p[0]};
      const V3 fn = glm::cross(e[0], e[1]);
      const double fl = glm::length(fn), el = glm::length(e[0]);
      FaceFit& fit = fits[f];
      if (!(fl > 0) || !(el > 0)) continue;
      fit.u = e[0] / el;
      fit.v = glm::cross(fn / fl, fit.u);
      // Normal equations of the 6 x 3 least-squares system in (ku, kuv, kv).
      glm::dmat3 A(0.0);
      V3 b(0.0);
      for (int i = 0; i < 3; ++i) {
        const double eu = glm::dot(e[i], fit.u), ev = glm::dot(e[i], fit.v);
        const V3 dn = n[(i + 2) % 3] - n[(i + 1) % 3];
        const double nu = glm::dot(dn, fit.u), nvv = glm::dot(dn, fit.v);
        // Rows (eu, ev, 0) -> nu and (0, eu, ev) -> nvv.
        A[0][0] += eu * eu, A[1][1] += eu * eu + ev * ev, A[2][2] += ev * ev;
        A[1][0] += eu * ev, A[0][1] += eu * ev, A[2][1] += eu * ev, A[1][2] += eu * ev;
        b.x += nu * eu, b.y += nu * ev + nvv * eu, b.z += nvv * ev;
      }
      const double det = glm::determinant(A);
      if (!(std::abs(det) > 1e-300)) continue;
      const V3 k = glm::inverse(A) * b;
      fit.ku = k.x, fit.kuv = k.y, fit.kv = k.z;
      fit.ok = std::isfinite(k.x) && std::isfinite(k.y) && std::isfinite(k.z);
    }
  });

  // Per vertex: the weighted average of its faces' tensors, rotated into its frame.
  const VertexTriangles& vt = g.vertexTriangles();
  parallel::forRange<std::size_t>(0, nv, 1024, [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      double ku = 0, kuv = 0, kv = 0, wsum = 0;
      for (Index k = vt.offsets[i]; k < vt.offsets[i + 1]; ++k) {
        const Index f = vt.items[k];
        const FaceFit& fit = fits[f];
        if (!fit.ok) continue;
        const int corner = triangles[f][0] == i ? 0 : (triangles[f][1] == i ? 1 : 2);
        const double w = mixedArea[3 * f + corner];
        // The vertex frame rotated into the face's plane, then the face tensor expressed in it.
        const auto [u1, v1, u2, v2] = detail::frameInFace(pu[i], pv[i], glm::cross(fit.u, fit.v), fit.u, fit.v);
        ku += w * (fit.ku * u1 * u1 + 2 * fit.kuv * u1 * v1 + fit.kv * v1 * v1);
        kuv += w * (fit.ku * u1 * u2 + fit.kuv * (u1 * v2 + u2 * v1) + fit.kv * v1 * v2);
        kv += w * (fit.ku * u2 * u2 + 2 * fit.kuv * u2 * v2 + fit.kv * v2 * v2);
        wsum += w;
      }
      if (!(wsum > 0)) continue;
      ku /= wsum, kuv /= wsum, kv /= wsum;
      // The principal curvatures and directions: the eigen-decomposition of [[ku, kuv], [kuv, kv]].
      const Symmetric2Eigen eig = symmetricEigen2(ku, kuv, kv);
      storeEstimate(c, i, eig.l1, eig.l2, eig.e1.x * pu[i] + eig.e1.y * pv[i]);
    }
  });
  return c;
}

} // namespace nprt::preprocess
