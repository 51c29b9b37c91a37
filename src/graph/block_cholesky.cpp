#include "block_cholesky.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rfidslam::graph::detail {
namespace {

std::size_t to_size(int v) { return static_cast<std::size_t>(v); }

// Forward substitution L z = y for a small lower-triangular L, in place, column by column.
// Written out because Eigen's triangularView<Lower>().solve() on fixed 3 x 3 blocks goes
// through its blocked general path (packing, level-3 kernels): on ais2klinik that path cost
// 0.11 G instructions of the 0.19 G of the 7 factorisations (callgrind, docs/benchmarks.md).
template <int B, typename M>
void lower_solve_in_place(const Eigen::Matrix<double, B, B>& L, M& y) {
  for (int c = 0; c < y.cols(); ++c) {
    for (int r = 0; r < B; ++r) {
      double s = y(r, c);
      for (int q = 0; q < r; ++q) s -= L(r, q) * y(q, c);
      y(r, c) = s / L(r, r);
    }
  }
}

// Dense Cholesky of a small symmetric block, d = L L^T (lower triangle of d read); false if d
// is not positive definite. Written out for the same reason (Eigen's LLT on a 3 x 3 block
// costs ~220 instructions).
template <int B>
bool small_cholesky(const Eigen::Matrix<double, B, B>& d, Eigen::Matrix<double, B, B>& L) {
  L.setZero();
  for (int j = 0; j < B; ++j) {
    double pivot = d(j, j);
    for (int q = 0; q < j; ++q) pivot -= L(j, q) * L(j, q);
    if (!(pivot > 0.0)) return false;  // also catches NaN
    L(j, j) = std::sqrt(pivot);
    for (int r = j + 1; r < B; ++r) {
      double s = d(r, j);
      for (int q = 0; q < j; ++q) s -= L(r, q) * L(j, q);
      L(r, j) = s / L(j, j);
    }
  }
  return true;
}

// Back substitution L^T x = y for a small lower-triangular L, in place.
template <int B, typename V>
void lower_transpose_solve_in_place(const Eigen::Matrix<double, B, B>& L, V& y) {
  for (int r = B - 1; r >= 0; --r) {
    double s = y(r);
    for (int q = r + 1; q < B; ++q) s -= L(q, r) * y(q);
    y(r) = s / L(r, r);
  }
}

}  // namespace

template <int B>
bool BlockCholesky<B>::fits(const SparseMatrix& H) {
  const int n = static_cast<int>(H.cols());
  if (n % B != 0 || H.rows() != H.cols()) return false;
  const int* outer = H.outerIndexPtr();
  const int* inner = H.innerIndexPtr();
  for (int c = 0; c < n / B; ++c) {
    const int first = outer[c * B];
    const int above = outer[c * B + 1] - first - 1;  // rows above the diagonal, column 0
    if (above < 0 || above % B != 0) return false;
    for (int j = 0; j < B; ++j) {
      const int start = outer[c * B + j];
      if (outer[c * B + j + 1] - start != above + j + 1) return false;
      for (int q = 0; q < above; ++q) {
        const int row = inner[start + q];
        if (row != inner[first + q] || (q % B != 0 && row != inner[start + q - 1] + 1) ||
            (q % B == 0 && row % B != 0) || row >= c * B) {
          return false;
        }
      }
      for (int i = 0; i <= j; ++i) {
        if (inner[start + above + i] != c * B + i) return false;
      }
    }
  }
  return true;
}

template <int B>
void BlockCholesky<B>::analyze(const SparseMatrix& H) {
  blocks_ = static_cast<int>(H.cols()) / B;
  const std::size_t n = to_size(blocks_);
  const int* outer = H.outerIndexPtr();
  const int* inner = H.innerIndexPtr();
  above_start_.assign(n + 1, 0);
  above_.clear();
  for (int c = 0; c < blocks_; ++c) {
    const int first = outer[c * B];
    const int above = (outer[c * B + 1] - first - 1) / B;
    for (int q = 0; q < above; ++q) above_.push_back(inner[first + q * B] / B);
    above_start_[to_size(c) + 1] = static_cast<int>(above_.size());
  }
  // Block elimination tree and column counts of L (Eigen's analyzePattern_preordered).
  parent_.assign(n, -1);
  tags_.assign(n, -1);
  L_count_.assign(n, 0);
  for (int k = 0; k < blocks_; ++k) {
    tags_[to_size(k)] = k;
    for (int q = above_start_[to_size(k)]; q < above_start_[to_size(k) + 1]; ++q) {
      for (int i = above_[to_size(q)]; tags_[to_size(i)] != k; i = parent_[to_size(i)]) {
        if (parent_[to_size(i)] == -1) parent_[to_size(i)] = k;
        ++L_count_[to_size(i)];
        tags_[to_size(i)] = k;
      }
    }
  }
  L_start_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) L_start_[i + 1] = L_start_[i] + L_count_[i];
  L_row_.assign(to_size(L_start_[n]), 0);
  L_.assign(to_size(L_start_[n]), Block::Zero());
  diagonal_.assign(n, Block::Zero());
  y_.assign(n, Block::Zero());
  pattern_.assign(n, 0);
}

template <int B>
bool BlockCholesky<B>::factorize(const SparseMatrix& H, double min_relative_pivot) {
  const double* values = H.valuePtr();
  const int* outer = H.outerIndexPtr();
  const int n = blocks_;
  std::fill(L_count_.begin(), L_count_.end(), 0);
  std::fill(tags_.begin(), tags_.end(), -1);
  double min_pivot = std::numeric_limits<double>::infinity();
  double max_pivot = 0.0;
  for (int k = 0; k < n; ++k) {
    // Scatter A's block column k into y and find the row pattern of L(k, :) by walking the
    // elimination tree from each block above the diagonal.
    int top = n;
    tags_[to_size(k)] = k;
    const int first_above = above_start_[to_size(k)];
    const int above = above_start_[to_size(k) + 1] - first_above;
    for (int q = 0; q < above; ++q) {
      int i = above_[to_size(first_above + q)];
      Block& y = y_[to_size(i)];
      for (int j = 0; j < B; ++j) {
        const double* column = values + outer[k * B + j] + q * B;
        for (int r = 0; r < B; ++r) y(r, j) = column[r];
      }
      int length = 0;
      for (; tags_[to_size(i)] != k; i = parent_[to_size(i)]) {
        pattern_[to_size(length++)] = i;
        tags_[to_size(i)] = k;
      }
      while (length > 0) pattern_[to_size(--top)] = pattern_[to_size(--length)];
    }
    Block d;
    for (int j = 0; j < B; ++j) {
      const double* column = values + outer[k * B + j] + above * B;
      for (int r = 0; r <= j; ++r) d(r, j) = d(j, r) = column[r];
    }
    for (; top < n; ++top) {
      const int i = pattern_[to_size(top)];
      // z = L_ii^-1 y_i; L(k, i) = z^T; then A's remaining column k loses L(:, i) z.
      Block z = y_[to_size(i)];
      lower_solve_in_place<B>(diagonal_[to_size(i)], z);
      y_[to_size(i)].setZero();
      const int begin = L_start_[to_size(i)];
      const int end = begin + L_count_[to_size(i)];
      for (int p = begin; p < end; ++p) y_[to_size(L_row_[to_size(p)])].noalias() -= L_[to_size(p)] * z;
      d.noalias() -= z.transpose() * z;
      L_row_[to_size(end)] = k;
      L_[to_size(end)] = z.transpose();
      ++L_count_[to_size(i)];
    }
    Block& L_kk = diagonal_[to_size(k)];
    if (!small_cholesky<B>(d, L_kk)) return false;
    const Vector pivots = L_kk.diagonal().cwiseAbs2();  // = scalar LDL^T's D
    min_pivot = std::min(min_pivot, pivots.minCoeff());
    max_pivot = std::max(max_pivot, pivots.maxCoeff());
  }
  return n == 0 || min_pivot > min_relative_pivot * max_pivot;
}

template <int B>
void BlockCholesky<B>::solve_in_place(double* x) const {
  using Map = Eigen::Map<Vector>;
  const int n = blocks_;
  for (int i = 0; i < n; ++i) {  // L u = b
    Map x_i(x + i * B);
    Vector u_i = x_i;
    lower_solve_in_place<B>(diagonal_[to_size(i)], u_i);
    x_i = u_i;
    const int begin = L_start_[to_size(i)];
    for (int p = begin; p < begin + L_count_[to_size(i)]; ++p) {
      Map(x + L_row_[to_size(p)] * B).noalias() -= L_[to_size(p)] * u_i;
    }
  }
  for (int i = n - 1; i >= 0; --i) {  // L^T x = u
    Vector s = Map(x + i * B);
    const int begin = L_start_[to_size(i)];
    for (int p = begin; p < begin + L_count_[to_size(i)]; ++p) {
      s.noalias() -= L_[to_size(p)].transpose() * Map(x + L_row_[to_size(p)] * B);
    }
    lower_transpose_solve_in_place<B>(diagonal_[to_size(i)], s);
    Map(x + i * B) = s;
  }
}

template class BlockCholesky<2>;
template class BlockCholesky<3>;

}  // namespace rfidslam::graph::detail
