// Rusinkiewicz 2004, "Estimating Curvatures and Their Derivatives on Triangle Meshes" (3DPVT):
// per face, a least-squares fit of the second fundamental form II to the differences of the
// vertex normals along its three edges (II (e . u, e . v) = (dn . u, dn . v)); then each face's
// tensor is rotated into the frame of each of its vertices and averaged with the vertex's mixed
// Voronoi area in that face (Meyer et al. 2003) as the weight; the principal curvatures and
// directions are the eigen-decomposition of the averaged tensor. With outward normals dn = II dp
// makes convex positive.

#include "nprt/core/parallel.hpp"
#include "nprt/preprocess/curvature.hpp"

#include <glm/glm.hpp>

#include <cmath>

namespace nprt::preprocess {

namespace {
using V3 = glm::dvec3;

// Rotates the frame (u, v) about the axis orthogonal to both normals so that its normal becomes
// n (the rotation that moves the frame least).
void rotateFrame(V3& u, V3& v, const V3& n) {
  const V3 oldN = glm::cross(u, v);
  const double d = glm::dot(oldN, n);
  if (d <= -1.0) {
    u = -u, v = -v;
    return;
  }
  const V3 perp = n - d * oldN;
  const V3 dperp = (oldN + n) / (1.0 + d);
  u -= dperp * glm::dot(u, perp);
  v -= dperp * glm::dot(v, perp);
}

// Mixed Voronoi areas of the three corners of a triangle (Meyer et al. 2003, Fig. 4).
void cornerAreas(const V3 p[3], double area[3]) {
  const V3 e[3] = {p[2] - p[1], p[0] - p[2], p[1] - p[0]}; // e[i] opposite corner i
  const double l2[3] = {glm::dot(e[0], e[0]), glm::dot(e[1], e[1]), glm::dot(e[2], e[2])};
  const double twiceArea = glm::length(glm::cross(e[0], e[1]));
  const double a = 0.5 * twiceArea;
  // Barycentric weights of the circumcentre: l2[i] (l2[j] + l2[k] - l2[i]).
  const double bw[3] = {l2[0] * (l2[1] + l2[2] - l2[0]), l2[1] * (l2[2] + l2[0] - l2[1]),
                        l2[2] * (l2[0] + l2[1] - l2[2])};
  if (bw[0] <= 0)
    area[0] = 0.5 * a, area[1] = area[2] = 0.25 * a;
  else if (bw[1] <= 0)
    area[1] = 0.5 * a, area[0] = area[2] = 0.25 * a;
  else if (bw[2] <= 0)
    area[2] = 0.5 * a, area[0] = area[1] = 0.25 * a;
  else {
    const double scale = 0.5 * a / (bw[0] + bw[1] + bw[2]);
    area[0] = scale * (bw[1] + bw[2]);
    area[1] = scale * (bw[2] + bw[0]);
    area[2] = scale * (bw[0] + bw[1]);
  }
}
} // namespace

Curvature rusinkiewicz2004(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                           NormalWeighting weighting) {
  const std::size_t nv = positions.size(), nf = triangles.size();
  Curvature c = unestimated(positions, triangles, weighting);

  // Per vertex frame: any orthonormal (u, v) with u x v = n (the default frame).
  std::vector<V3> pu(nv), pv(nv);
  for (std::size_t i = 0; i < nv; ++i) pu[i] = V3(c.t1[i]), pv[i] = V3(c.t2[i]);

  // Per face: II in the face frame (e0 direction, n x e0), and the corner weights.
  struct FaceFit {
    V3 u, v;
    double ku = 0, kuv = 0, kv = 0;
    double w[3] = {0, 0, 0};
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
      cornerAreas(p, fit.w);
      fit.ok = std::isfinite(k.x) && std::isfinite(k.y) && std::isfinite(k.z);
    }
  });

  // Per vertex: the weighted average of its faces' tensors, rotated into its frame.
  const VertexTriangles vt = vertexTriangles(nv, triangles);
  parallel::forRange<std::size_t>(0, nv, 1024, [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      double ku = 0, kuv = 0, kv = 0, wsum = 0;
      for (Index k = vt.offsets[i]; k < vt.offsets[i + 1]; ++k) {
        const Index f = vt.items[k];
        const FaceFit& fit = fits[f];
        if (!fit.ok) continue;
        const int corner = triangles[f][0] == i ? 0 : (triangles[f][1] == i ? 1 : 2);
        const double w = fit.w[corner];
        // The vertex frame rotated into the face's plane, then the face tensor expressed in it.
        V3 ru = pu[i], rv = pv[i];
        rotateFrame(ru, rv, glm::cross(fit.u, fit.v));
        const double u1 = glm::dot(ru, fit.u), v1 = glm::dot(ru, fit.v);
        const double u2 = glm::dot(rv, fit.u), v2 = glm::dot(rv, fit.v);
        ku += w * (fit.ku * u1 * u1 + 2 * fit.kuv * u1 * v1 + fit.kv * v1 * v1);
        kuv += w * (fit.ku * u1 * u2 + fit.kuv * (u1 * v2 + u2 * v1) + fit.kv * v1 * v2);
        kv += w * (fit.ku * u2 * u2 + 2 * fit.kuv * u2 * v2 + fit.kv * v2 * v2);
        wsum += w;
      }
      if (!(wsum > 0)) continue;
      ku /= wsum, kuv /= wsum, kv /= wsum;
      // Eigen-decomposition of [[ku, kuv], [kuv, kv]] by one rotation (no division by kuv).
      const double theta = 0.5 * std::atan2(2 * kuv, ku - kv);
      const double cs = std::cos(theta), sn = std::sin(theta);
      double k1 = cs * cs * ku + 2 * cs * sn * kuv + sn * sn * kv;
      double k2 = sn * sn * ku - 2 * cs * sn * kuv + cs * cs * kv;
      V3 d1 = cs * pu[i] + sn * pv[i];
      if (k1 < k2) std::swap(k1, k2), d1 = -sn * pu[i] + cs * pv[i];
      storeEstimate(c, i, k1, k2, d1);
    }
  });
  return c;
}

} // namespace nprt::preprocess
