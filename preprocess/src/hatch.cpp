#include "nprt/preprocess/hatch_coordinates.hpp"

#include "nprt/core/parallel.hpp"
#include "nprt/core/random.hpp"
#include "one_rings.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <glm/glm.hpp>

namespace nprt::preprocess {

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
  // Combing by breadth-first search, component by component, in index order.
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
  // The edge's equation o_b - o_a = d_ab, or nothing where the combed directions disagree.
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
  // The least-squares offsets: L o = r, L the graph Laplacian of the agreeing edges, r their
  // requests' divergence; conjugate gradients from the tree's solution (a tiny diagonal term
  // fixes each component's free constant near where the tree put it).
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixX2d rhs = Eigen::MatrixX2d::Zero(static_cast<Eigen::Index>(n), 2), guess(rhs);
  constexpr double kAnchor = 1e-9;
  for (std::size_t a = 0; a < n; ++a) {
    const auto ia = static_cast<Eigen::Index>(a);
    double degree = kAnchor;
    for (std::size_t k = rings.start[a]; k < rings.start[a + 1]; ++k) {
      const Index b = rings.at[k];
      glm::dvec2 d;
      if (!target(b, static_cast<Index>(a), d)) continue; // d: o_a - o_b
      degree += 1;
      entries.emplace_back(ia, static_cast<Eigen::Index>(b), -1.0);
      rhs(ia, 0) += d.x, rhs(ia, 1) += d.y;
    }
    entries.emplace_back(ia, ia, degree);
    rhs(ia, 0) += kAnchor * offset[a].x, rhs(ia, 1) += kAnchor * offset[a].y;
    guess(ia, 0) = offset[a].x, guess(ia, 1) = offset[a].y;
  }
  Eigen::SparseMatrix<double> laplacian(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  laplacian.setFromTriplets(entries.begin(), entries.end());
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> cg;
  cg.setMaxIterations(iterations);
  cg.setTolerance(1e-10);
  cg.compute(laplacian);
  const Eigen::MatrixX2d solved = cg.solveWithGuess(rhs, guess);
  for (std::size_t v = 0; v < n; ++v)
    offset[v] = glm::dvec2(solved(static_cast<Eigen::Index>(v), 0), solved(static_cast<Eigen::Index>(v), 1));
  std::vector<FaceHatch> out(triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const Triangle& tr = triangles[f];
    for (int s = 0; s < 3; ++s) {
      const Index a = tr[s];
      for (int c = 0; c < 3; ++c) out[f][3 * c + s] = glm::vec2(frame(a, tangent(a, tr[c])) + offset[a]);
    }
  }
  return out;
}

} // namespace nprt::preprocess
