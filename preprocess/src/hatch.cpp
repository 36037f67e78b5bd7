#include "nprt/preprocess/hatch_coordinates.hpp"

#include "connection_laplacian.hpp"
#include "nprt/core/parallel.hpp"
#include "nprt/core/random.hpp"
#include "one_rings.hpp"

#include <glm/glm.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace nprt::preprocess {

namespace {
/// The inverse iteration's shift (against a vertex's cotangent weights, about 3.5 in all) and steps: on
/// the horse, 2 steps of 100 conjugate-gradient iterations draw the same strokes as 4 of 200
/// (bench/hatch_metrics.py within 0.01 on every figure but the far view's one-direction share)
/// in a sixth of the time.
constexpr double kShift = 1e-3;
constexpr int kInverseSteps = 2;
/// A face takes one chart where each edge's phase difference is within this many times its
/// length of what the edge asks: 92% of the horse's faces, 81% of the camel's (at 0.5 fewer, and
/// their strokes came out ghosted again; unbounded, the faces at a pattern's zeros were a grey
/// blur).
constexpr double kStretch = 1.0;
} // namespace

std::vector<FaceHatch> hatchCoordinates(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                                        const std::vector<glm::vec3>& normals, const std::vector<glm::vec3>& t1,
                                        const std::vector<glm::vec3>& t2, float scale) {
  std::vector<FaceHatch> out(triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const Triangle& tr = triangles[f];
    for (int s = 0; s < 3; ++s) {
      const Index a = tr[s];
      const glm::vec3 n = normals[a];
      for (int c = 0; c < 3; ++c) {
        const glm::vec3 d = positions[tr[c]] - positions[a]; // v_ab, v_ac (zero at a)
        const glm::vec3 tangent = d - glm::dot(d, n) * n;    // eq. (1), (2)
        out[f][3 * c + s] = scale * glm::vec2(glm::dot(tangent, t1[a]), glm::dot(tangent, t2[a])); // eq. (3), (4)
      }
    }
  }
  return out;
}

std::vector<FaceHatch> seamlessHatchCoordinates(const std::vector<glm::vec3>& positions,
                                                const std::vector<Triangle>& triangles,
                                                const std::vector<glm::vec3>& normals, const std::vector<glm::vec3>& t1,
                                                const std::vector<glm::vec3>& t2, float scale, std::uint64_t seed,
                                                int iterations) {
  const std::size_t n = positions.size();
  const OneRings rings(n, triangles);
  // Combing by breadth-first search, component by component, in index order; the search tree's
  // phases (exact along its edges) start the stripe patterns below.
  std::vector<float> sign(n, 0.0F);
  std::vector<glm::dvec2> offset(n, glm::dvec2(0.0));
  std::vector<Index> queue;
  queue.reserve(n);
  SplitMix64 random{seed};
  auto frame = [&](Index v, const glm::dvec3& d) { // sigma_v R_v d, scaled
    return static_cast<double>(sign[v]) * scale *
           glm::dvec2(glm::dot(d, glm::dvec3(t1[v])), glm::dot(d, glm::dvec3(t2[v])));
  };
  auto tangent = [&](Index a, Index b) { // b - a in a's tangent plane (the report's eq. 1, 2)
    const glm::dvec3 d = glm::dvec3(positions[b]) - glm::dvec3(positions[a]);
    const glm::dvec3 nv(normals[a]);
    return d - glm::dot(d, nv) * nv;
  };
  // What the edge asks, o_b - o_a = d_ab, or nothing where the combed directions disagree.
  auto target = [&](Index a, Index b, glm::dvec2& d) {
    if (sign[a] * sign[b] * glm::dot(t1[a], t1[b]) <= 0.0F) return false;
    d = 0.5 * (frame(a, tangent(a, b)) - frame(b, tangent(b, a)));
    return true;
  };
  for (std::size_t root = 0; root < n; ++root) {
    if (sign[root] != 0.0F) continue;
    sign[root] = 1.0F;
    offset[root] = glm::dvec2(random.uniform(), random.uniform());
    queue.assign(1, static_cast<Index>(root));
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const Index a = queue[q];
      for (std::size_t k = rings.start[a]; k < rings.start[a + 1]; ++k) {
        const Index b = rings.at[k];
        if (sign[b] != 0.0F) continue;
        sign[b] = glm::dot(t1[a], t1[b]) * sign[a] < 0.0F ? -1.0F : 1.0F;
        glm::dvec2 d;
        offset[b] = target(a, b, d) ? offset[a] + d : offset[a];
        queue.push_back(b);
      }
    }
  }
  // The edges whose combed frames agree, each with the difference it asks for (o_b - o_a) and
  // each of its triangles' halves of the cotangent weight (clamped at 0, as the line field's):
  // the discrete Dirichlet energy, which a mesh's diagonals do not bias (with equal weights the
  // cylinder's stripes came out sheared by its triangulation).
  struct Edge {
    Index a, b;
    double w;
    glm::dvec2 d;
  };
  std::vector<Edge> edges;
  edges.reserve(3 * triangles.size());
  for (const Triangle& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const Index a = t[(k + 1) % 3], b = t[(k + 2) % 3];
      const glm::dvec3 o(positions[t[k]]);
      const glm::dvec3 u = glm::dvec3(positions[a]) - o, v = glm::dvec3(positions[b]) - o;
      const double area2 = glm::length(glm::cross(u, v));
      const double w = area2 > 0 ? std::max(0.5 * glm::dot(u, v) / area2, 0.0) : 0.0;
      glm::dvec2 d;
      if (w > 0 && target(a, b, d)) edges.push_back({a, b, w, d});
    }
  // One stripe pattern for s and one for t (Knoppel, Crane, Pinkall and Schroder 2015): a unit
  // complex psi_v per vertex, psi_b ~ e^{2 pi i d} psi_a along every agreeing edge, the texture
  // coordinate arg(psi) / 2 pi. Only the coordinates modulo a tile matter (the map repeats), so the
  // field's curl, which no real-valued parametrisation absorbs (least squares over the reals
  // shrank the strokes' length around the horse's barrel to half), goes into whole tiles and the
  // pattern's few zeros. psi is the smallest eigenvector of the connection Laplacian, by inverse
  // iteration from the search tree's phases (exact along the tree: the error sits on the cut).
  std::array<std::vector<double>, 2> phase{std::vector<double>(n), std::vector<double>(n)};
  parallel::forEach<int>(0, 2, [&](int axis) {
    std::vector<ConnectionTerm> terms;
    terms.reserve(edges.size());
    for (const Edge& e : edges) terms.push_back({e.b, e.a, e.w, std::polar(1.0, 2 * M_PI * e.d[axis])});
    const ConnectionMatrix A = connectionMatrix(n, terms, [&](std::size_t, double w) { return w + kShift; });
    std::vector<Complex> x(n), y(n);
    for (std::size_t v = 0; v < n; ++v) {
      const double angle = 2 * M_PI * offset[v][axis];
      x[v] = {static_cast<float>(std::cos(angle)), static_cast<float>(std::sin(angle))};
    }
    for (int step = 0; step < kInverseSteps; ++step) {
      y = x; // the solve starts from its right-hand side
      conjugateGradients(A, x, y, 1e-3, iterations);
      double norm = 0;
      for (const Complex& c : y) norm += double(c.re) * c.re + double(c.im) * c.im;
      if (!(norm > 0) || !std::isfinite(norm)) break; // kept as it was
      const auto k = static_cast<float>(std::sqrt(static_cast<double>(n) / norm));
      for (std::size_t v = 0; v < n; ++v) x[v] = {k * y[v].re, k * y[v].im};
    }
    for (std::size_t v = 0; v < n; ++v)
      phase[static_cast<std::size_t>(axis)][v] = std::atan2(x[v].im, x[v].re) / (2 * M_PI);
  });
  auto phaseAt = [&](Index v) { return glm::dvec2(phase[0][v], phase[1][v]); };
  std::vector<FaceHatch> out(triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const Triangle& tr = triangles[f];
    // One chart for the whole face where its edges agree and the patterns have no zero in it:
    // each corner's phase moved by whole tiles to the nearest of what the edge from corner 0
    // asks; all three sets the same, so the shader's blend of them is that one chart and no
    // stroke is drawn twice.
    glm::dvec2 d1, d2, d12;
    if (target(tr[0], tr[1], d1) && target(tr[0], tr[2], d2) && target(tr[1], tr[2], d12)) {
      const glm::dvec2 p0 = phaseAt(tr[0]);
      auto unwrap = [&](Index c, glm::dvec2 d) {
        const glm::dvec2 p = phaseAt(c);
        return p + glm::round(p0 + d - p);
      };
      const glm::dvec2 p1 = unwrap(tr[1], d1), p2 = unwrap(tr[2], d2);
      // Near a zero of a pattern its phase turns fast (the chart's strokes would be squeezed into
      // a grey blur by the level of detail): there too, unless every edge's phase difference is
      // close to what the edge asks (kStretch; a whole tile off means a zero inside).
      auto close = [&](glm::dvec2 got, glm::dvec2 asked) {
        return glm::length(got - asked) <= kStretch * glm::length(asked);
      };
      if (close(p1 - p0, d1) && close(p2 - p0, d2) && close(p2 - p1, d12)) {
        for (int s = 0; s < 3; ++s)
          out[f][s] = glm::vec2(p0), out[f][3 + s] = glm::vec2(p1), out[f][6 + s] = glm::vec2(p2);
        continue;
      }
    }
    // Elsewhere (across a comb seam, around a zero) each corner's own chart, blended.
    for (int s = 0; s < 3; ++s) {
      const Index a = tr[s];
      for (int c = 0; c < 3; ++c) out[f][3 * c + s] = glm::vec2(frame(a, tangent(a, tr[c])) + phaseAt(a));
    }
  }
  return out;
}

} // namespace nprt::preprocess
