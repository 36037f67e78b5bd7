#pragma once
// The energy sum_e w_e |u_i - r_e u_j|^2 + sum_v d_v |u_v|^2 over complex values u_v, one per
// vertex, r_e a unit complex number per edge (a connection: how j's frame turns into i's): its
// Hermitian positive definite matrix, in compressed rows of complex entries, and conjugate
// gradients on it. Used for the smoothest line field (Knoppel, Crane, Pinkall and Schroder 2013:
// r = e^{2 i phi}, the doubled transport angle) and for stripe patterns (Knoppel, Crane, Pinkall
// and Schroder 2015: r = e^{i omega}, the phase a stripe advances along the edge).
//
// Ours rather than Eigen's sparse matrix: Eigen's complex<float> packets load 8-byte pairs at
// 4-byte alignment (undefined behaviour that UBSan stops on), and its real form of the complex
// matrix (2 x 2 blocks) moved four times the bytes per product: 1.75 ms a product on the horse.

#include "nprt/core/parallel.hpp"
#include "nprt/preprocess/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <utility>
#include <vector>

namespace nprt::preprocess {

struct ConnectionTerm {
  Index i, j;
  double w;
  std::complex<double> r;
};

/// A complex number as two floats, multiplied by hand (std::complex's operator* checks for
/// infinities through a library call).
struct Complex {
  float re = 0, im = 0;
};

struct ConnectionMatrix {
  std::vector<std::size_t> start; ///< row v's off-diagonal entries: [start[v], start[v + 1])
  std::vector<Index> column;
  std::vector<Complex> value;
  std::vector<float> diagonal; ///< real: the matrix is Hermitian

  std::size_t size() const { return diagonal.size(); }
  /// y = A x, rows in parallel (each row's sum in its own order: the same bits on any threads).
  void multiply(const std::vector<Complex>& x, std::vector<Complex>& y) const {
    parallel::forRange<std::size_t>(0, size(), 1024, [&](parallel::Range<std::size_t> rows) {
      for (std::size_t v = rows.begin(); v < rows.end(); ++v) {
        float re = diagonal[v] * x[v].re, im = diagonal[v] * x[v].im;
        for (std::size_t k = start[v]; k < start[v + 1]; ++k) {
          const Complex a = value[k], b = x[column[k]];
          re += a.re * b.re - a.im * b.im, im += a.re * b.im + a.im * b.re;
        }
        y[v] = {re, im};
      }
    });
  }
};

/// The matrix above over n vertices: (i, i) += w, (j, j) += w, (i, j) -= w r, (j, i) -= w conj(r)
/// for each term (an edge's terms summed in double, in their order), vertex v's diagonal being
/// diagonalOf(v, W_v) for W_v the sum of its terms' weights (called on any thread).
template <class Diagonal>
ConnectionMatrix connectionMatrix(std::size_t n, const std::vector<ConnectionTerm>& terms, const Diagonal& diagonalOf) {
  // Each term's two entries bucketed by row in the terms' order; then, rows in parallel, each
  // row's (a dozen or so) sorted by column, stably (insertion: a stable sort's order, without
  // std::stable_sort's buffer a row), and the same column's summed in that order.
  std::vector<std::size_t> at(n + 1, 0);
  std::vector<double> weights(n, 0.0);
  for (const ConnectionTerm& t : terms) ++at[t.i + 1], ++at[t.j + 1], weights[t.i] += t.w, weights[t.j] += t.w;
  for (std::size_t v = 0; v < n; ++v) at[v + 1] += at[v];
  using Entry = std::pair<Index, std::complex<double>>;
  std::vector<Entry> entries(at[n]);
  {
    std::vector<std::size_t> fill(at.begin(), at.end() - 1);
    for (const ConnectionTerm& t : terms) {
      entries[fill[t.i]++] = {t.j, -t.w * t.r};
      entries[fill[t.j]++] = {t.i, -t.w * std::conj(t.r)};
    }
  }
  ConnectionMatrix m;
  m.start.assign(n + 1, 0);
  parallel::forRange<std::size_t>(0, n, 1024, [&](parallel::Range<std::size_t> rows) {
    for (std::size_t v = rows.begin(); v < rows.end(); ++v) {
      Entry* const first = entries.data() + at[v];
      Entry* const last = entries.data() + at[v + 1];
      for (Entry* e = first + 1; e < last; ++e) // insertion sort: equal columns keep their order
        for (Entry* k = e; k > first && k->first < (k - 1)->first; --k) std::swap(*k, *(k - 1));
      std::size_t columns = 0;
      for (Entry* e = first; e < last; ++e) columns += e == first || e->first != (e - 1)->first;
      m.start[v + 1] = columns;
    }
  });
  for (std::size_t v = 0; v < n; ++v) m.start[v + 1] += m.start[v];
  m.column.resize(m.start[n]);
  m.value.resize(m.start[n]);
  m.diagonal.resize(n);
  parallel::forRange<std::size_t>(0, n, 1024, [&](parallel::Range<std::size_t> rows) {
    for (std::size_t v = rows.begin(); v < rows.end(); ++v) {
      std::size_t out = m.start[v];
      for (std::size_t k = at[v]; k < at[v + 1];) {
        std::complex<double> sum = 0;
        std::size_t e = k;
        for (; e < at[v + 1] && entries[e].first == entries[k].first; ++e) sum += entries[e].second;
        m.column[out] = entries[k].first;
        m.value[out++] = {static_cast<float>(sum.real()), static_cast<float>(sum.imag())};
        k = e;
      }
      m.diagonal[v] = static_cast<float>(diagonalOf(v, weights[v]));
    }
  });
  return m;
}

/// Sums f(v) over [0, n) in fixed chunks of kChunk, each chunk's partial in double on any thread,
/// the partials added in chunk order: the same bits whatever the thread count.
inline constexpr std::size_t kChunk = 4096;
/// body(c, first, last) for every chunk c = [first, last) of [0, n), in parallel.
template <class F> void forChunks(std::size_t n, const F& body) {
  parallel::forEach<std::size_t>(0, (n + kChunk - 1) / kChunk,
                                 [&](std::size_t c) { body(c, c * kChunk, std::min(n, (c + 1) * kChunk)); });
}
template <class F> double chunkedSum(std::size_t n, const F& f) {
  std::vector<double> partial((n + kChunk - 1) / kChunk, 0.0);
  forChunks(n, [&](std::size_t c, std::size_t first, std::size_t last) {
    double s = 0;
    for (std::size_t v = first; v < last; ++v) s += f(v);
    partial[c] = s;
  });
  double total = 0;
  for (double s : partial) total += s;
  return total;
}

/// Preconditioned conjugate gradients (Jacobi: the diagonal) for A x = b from x's value, until
/// |b - A x| <= tolerance |b| or after maxIterations; returns the iterations taken. Each
/// iteration is the product and two passes over the vectors (the updates of x and r, the
/// preconditioning and both dot products fused in one).
inline int conjugateGradients(const ConnectionMatrix& A, const std::vector<Complex>& b, std::vector<Complex>& x,
                              double tolerance, int maxIterations) {
  const std::size_t n = A.size();
  std::vector<Complex> r(n), z(n), p(n), q(n);
  std::vector<float> inverse(n);
  for (std::size_t v = 0; v < n; ++v) inverse[v] = A.diagonal[v] > 0 ? 1.0F / A.diagonal[v] : 1.0F;
  auto norm2 = [](Complex c) { return double(c.re) * c.re + double(c.im) * c.im; };
  auto dot = [](Complex a, Complex c) { return double(a.re) * c.re + double(a.im) * c.im; }; // Re(a^H c)
  const double bb = chunkedSum(n, [&](std::size_t v) { return norm2(b[v]); });
  if (!(bb > 0)) {
    std::fill(x.begin(), x.end(), Complex{});
    return 0;
  }
  const double threshold = tolerance * tolerance * bb;
  A.multiply(x, q);
  double rr = 0, rz = 0;
  for (std::size_t v = 0; v < n; ++v) {
    r[v] = {b[v].re - q[v].re, b[v].im - q[v].im};
    z[v] = {inverse[v] * r[v].re, inverse[v] * r[v].im};
    rr += norm2(r[v]), rz += dot(r[v], z[v]);
  }
  if (rr <= threshold) return 0;
  p = z;
  std::vector<double> rrPart((n + kChunk - 1) / kChunk), rzPart(rrPart.size());
  for (int it = 1; it <= maxIterations; ++it) {
    A.multiply(p, q);
    const double pq = chunkedSum(n, [&](std::size_t v) { return dot(p[v], q[v]); }); // real: A is Hermitian
    if (!(pq > 0)) return it;
    const auto alpha = static_cast<float>(rz / pq);
    forChunks(n, [&](std::size_t c, std::size_t first, std::size_t last) {
      double sr = 0, sz = 0;
      for (std::size_t v = first; v < last; ++v) {
        x[v].re += alpha * p[v].re, x[v].im += alpha * p[v].im;
        r[v].re -= alpha * q[v].re, r[v].im -= alpha * q[v].im;
        z[v] = {inverse[v] * r[v].re, inverse[v] * r[v].im};
        sr += norm2(r[v]), sz += dot(r[v], z[v]);
      }
      rrPart[c] = sr, rzPart[c] = sz;
    });
    rr = 0;
    double next = 0;
    for (std::size_t c = 0; c < rrPart.size(); ++c) rr += rrPart[c], next += rzPart[c];
    if (rr <= threshold) return it;
    const auto beta = static_cast<float>(next / rz);
    rz = next;
    parallel::forRange<std::size_t>(0, n, kChunk, [&](parallel::Range<std::size_t> range) {
      for (std::size_t v = range.begin(); v < range.end(); ++v)
        p[v] = {z[v].re + beta * p[v].re, z[v].im + beta * p[v].im};
    });
  }
  return maxIterations;
}

} // namespace nprt::preprocess
