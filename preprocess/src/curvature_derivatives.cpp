// Rusinkiewicz 2004, section 4 (see curvature_derivatives.hpp). The face frame is the curvature
// fit's (curvature_rusinkiewicz.cpp): u along edge 0, v = n x u.

#include "nprt/preprocess/curvature_derivatives.hpp"

#include "nprt/core/parallel.hpp"
#include "rotate_frame.hpp"

#include <glm/glm.hpp>

#include <cmath>

namespace nprt::preprocess {

namespace {
using V3 = glm::dvec3;
using C4 = std::array<double, 4>; // C(u,u,u), C(u,u,v), C(u,v,v), C(v,v,v)

/// C in the frame (x, y) whose vectors have face coordinates (x.u, x.v) = (u1, v1) and
/// (y.u, y.v) = (u2, v2): the trilinear form evaluated on them.
C4 inFrame(const C4& c, double u1, double v1, double u2, double v2) {
  const auto [a, b, cc, d] = c;
  return {a * u1 * u1 * u1 + 3 * b * u1 * u1 * v1 + 3 * cc * u1 * v1 * v1 + d * v1 * v1 * v1,
          a * u1 * u1 * u2 + b * (u1 * u1 * v2 + 2 * u1 * v1 * u2) + cc * (2 * u1 * v1 * v2 + v1 * v1 * u2) +
              d * v1 * v1 * v2,
          a * u1 * u2 * u2 + b * (2 * u1 * u2 * v2 + v1 * u2 * u2) + cc * (u1 * v2 * v2 + 2 * v1 * u2 * v2) +
              d * v1 * v2 * v2,
          a * u2 * u2 * u2 + 3 * b * u2 * u2 * v2 + 3 * cc * u2 * v2 * v2 + d * v2 * v2 * v2};
}
} // namespace

std::vector<std::array<float, 4>> curvatureDerivatives(MeshGeometry& g, const Curvature& k) {
  const std::vector<glm::vec3>& positions = g.positions();
  const std::vector<Triangle>& triangles = g.triangles();
  const std::size_t nv = g.vertexCount(), nf = g.faceCount();
  const std::vector<double>& mixedArea = g.cornerMixedAreas();

  struct FaceFit {
    V3 u, v;
    C4 c{};
    bool ok = false;
  };
  std::vector<FaceFit> fits(nf);
  parallel::forRange<std::size_t>(0, nf, 1024, [&](const auto& r) {
    for (std::size_t f = r.begin(); f != r.end(); ++f) {
      const Triangle& t = triangles[f];
      if (!k.valid[t[0]] || !k.valid[t[1]] || !k.valid[t[2]]) continue;
      const V3 p[3] = {V3(positions[t[0]]), V3(positions[t[1]]), V3(positions[t[2]])};
      const V3 e[3] = {p[2] - p[1], p[0] - p[2], p[1] - p[0]};
      const V3 fn = glm::cross(e[0], e[1]);
      const double fl = glm::length(fn), el = glm::length(e[0]);
      if (!(fl > 0) || !(el > 0)) continue;
      FaceFit& fit = fits[f];
      fit.u = e[0] / el;
      fit.v = glm::cross(fn / fl, fit.u);
      // Each vertex's II = k1 T1 T1^T + k2 T2 T2^T, its frame rotated into the face's plane.
      double ii[3][3]; // uu, uv, vv
      for (int j = 0; j < 3; ++j) {
        const auto [u1, v1, u2, v2] = detail::frameInFace(V3(k.t1[t[j]]), V3(k.t2[t[j]]), fn / fl, fit.u, fit.v);
        const double k1 = k.k1[t[j]], k2 = k.k2[t[j]];
        ii[j][0] = k1 * u1 * u1 + k2 * u2 * u2;
        ii[j][1] = k1 * u1 * v1 + k2 * u2 * v2;
        ii[j][2] = k1 * v1 * v1 + k2 * v2 * v2;
      }
      // Edge i runs from vertex i+1 to i+2: dII = (a eu + b ev, b eu + c ev, c eu + d ev).
      glm::dmat4 A(0.0);
      glm::dvec4 b(0.0);
      for (int i = 0; i < 3; ++i) {
        const double eu = glm::dot(e[i], fit.u), ev = glm::dot(e[i], fit.v);
        const int from = (i + 1) % 3, to = (i + 2) % 3;
        for (int row = 0; row < 3; ++row) {
          glm::dvec4 x(0.0);
          x[row] = eu, x[row + 1] = ev;
          const double y = ii[to][row] - ii[from][row];
          A += glm::outerProduct(x, x);
          b += y * x;
        }
      }
      const double det = glm::determinant(A);
      if (!(std::abs(det) > 1e-300)) continue;
      const glm::dvec4 c = glm::inverse(A) * b;
      fit.c = {c[0], c[1], c[2], c[3]};
      fit.ok = std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2]) && std::isfinite(c[3]);
    }
  });

  std::vector<std::array<float, 4>> out(nv, {0.0F, 0.0F, 0.0F, 0.0F});
  const VertexTriangles& vt = g.vertexTriangles();
  parallel::forRange<std::size_t>(0, nv, 1024, [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      if (!k.valid[i]) continue;
      C4 sum{};
      double wsum = 0;
      for (Index j = vt.offsets[i]; j < vt.offsets[i + 1]; ++j) {
        const Index f = vt.items[j];
        const FaceFit& fit = fits[f];
        if (!fit.ok) continue;
        const int corner = triangles[f][0] == i ? 0 : (triangles[f][1] == i ? 1 : 2);
        const double w = mixedArea[3 * f + corner];
        const auto [u1, v1, u2, v2] =
            detail::frameInFace(V3(k.t1[i]), V3(k.t2[i]), glm::cross(fit.u, fit.v), fit.u, fit.v);
        const C4 c = inFrame(fit.c, u1, v1, u2, v2);
        for (int q = 0; q < 4; ++q) sum[q] += w * c[q];
        wsum += w;
      }
      if (!(wsum > 0)) continue;
      for (int q = 0; q < 4; ++q) out[i][q] = static_cast<float>(sum[q] / wsum);
    }
  });
  return out;
}

} // namespace nprt::preprocess
