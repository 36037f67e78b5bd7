#pragma once
// The energy sum_e w_e |u_i - r_e u_j|^2 + sum_v d_v |u_v|^2 over complex values u_v, one per
// vertex, r_e a unit complex number per edge (a connection: how j's frame turns into i's), as the
// Hermitian matrix of its quadratic form in real form: u_v = x_v + i y_v at rows 2v, 2v + 1, a
// complex entry a + ib the block [a -b; b a] (symmetric as a whole). Used for the smoothest line
// field (Knoppel, Crane, Pinkall and Schroder 2013: r = e^{2 i phi}, the doubled transport angle)
// and for stripe patterns (Knoppel, Crane, Pinkall and Schroder 2015: r = e^{i omega}, the phase a
// stripe advances along the edge). Real float rather than complex<float>: Eigen's complex<float>
// packets load 8-byte pairs at 4-byte alignment, undefined behaviour that UBSan stops on.

#include "nprt/preprocess/mesh.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

#include <complex>
#include <vector>

namespace nprt::preprocess {

struct ConnectionTerm {
  Index i, j;
  double w;
  std::complex<double> r;
};

/// The matrix above over n vertices; the terms' blocks are entered in their order, then the
/// diagonal blocks in vertex order, vertex v's being diagonal(v, W_v) for W_v the sum of its terms'
/// weights (W_v + d_v, in whatever order of additions the caller keeps).
template <class Diagonal> Eigen::SparseMatrix<float, Eigen::RowMajor>
connectionMatrix(std::size_t n, const std::vector<ConnectionTerm>& terms, const Diagonal& diagonalOf) {
  std::vector<Eigen::Triplet<float>> entries;
  entries.reserve(8 * terms.size() + 4 * n);
  auto block = [&](Index i, Index j, std::complex<double> z) {
    const int r = 2 * static_cast<int>(i), q = 2 * static_cast<int>(j);
    const auto a = static_cast<float>(z.real()), b = static_cast<float>(z.imag());
    entries.emplace_back(r, q, a), entries.emplace_back(r, q + 1, -b);
    entries.emplace_back(r + 1, q, b), entries.emplace_back(r + 1, q + 1, a);
  };
  std::vector<double> diagonal(n, 0.0);
  for (const ConnectionTerm& t : terms) {
    // w |u_i - r u_j|^2: (i, i) += w, (j, j) += w, (i, j) -= w r, (j, i) -= w conj(r).
    diagonal[t.i] += t.w, diagonal[t.j] += t.w;
    block(t.i, t.j, -t.w * t.r);
    block(t.j, t.i, -t.w * std::conj(t.r));
  }
  for (std::size_t v = 0; v < n; ++v) block(static_cast<Index>(v), static_cast<Index>(v), diagonalOf(v, diagonal[v]));
  const auto size = static_cast<Eigen::Index>(2 * n);
  Eigen::SparseMatrix<float, Eigen::RowMajor> A(size, size);
  A.setFromTriplets(entries.begin(), entries.end());
  return A;
}

/// Conjugate gradients on it (symmetric positive definite), preconditioned by the diagonal;
/// row-major, so that Eigen's product of the full matrix runs row by row.
using ConnectionSolver =
    Eigen::ConjugateGradient<Eigen::SparseMatrix<float, Eigen::RowMajor>, Eigen::Lower | Eigen::Upper>;

} // namespace nprt::preprocess
