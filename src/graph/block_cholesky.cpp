#include "block_cholesky.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <limits>

namespace rfidslam::graph::detail {
namespace {

std::size_t to_size(int v) { return static_cast<std::size_t>(v); }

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
      const Block z = diagonal_[to_size(i)].template triangularView<Eigen::Lower>().solve(y_[to_size(i)]);
      y_[to_size(i)].setZero();
      const int begin = L_start_[to_size(i)];
      const int end = begin + L_count_[to_size(i)];
      for (int p = begin; p < end; ++p) y_[to_size(L_row_[to_size(p)])].noalias() -= L_[to_size(p)] * z;
      d.noalias() -= z.transpose() * z;
      L_row_[to_size(end)] = k;
      L_[to_size(end)] = z.transpose();
      ++L_count_[to_size(i)];
    }
    const Eigen::LLT<Block> llt(d);
    if (llt.info() != Eigen::Success) return false;
    const Vector pivots = llt.matrixLLT().diagonal().cwiseAbs2();  // = scalar LDL^T's D
    min_pivot = std::min(min_pivot, pivots.minCoeff());
    max_pivot = std::max(max_pivot, pivots.maxCoeff());
    diagonal_[to_size(k)] = llt.matrixL();
  }
  return n == 0 || min_pivot > min_relative_pivot * max_pivot;
}

template <int B>
void BlockCholesky<B>::solve_in_place(double* x) const {
  using Map = Eigen::Map<Vector>;
  const int n = blocks_;
  for (int i = 0; i < n; ++i) {  // L u = b
    Map x_i(x + i * B);
    diagonal_[to_size(i)].template triangularView<Eigen::Lower>().solveInPlace(x_i);
    const Vector u_i = x_i;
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
    diagonal_[to_size(i)].template triangularView<Eigen::Lower>().transpose().solveInPlace(s);
    Map(x + i * B) = s;
  }
}

template class BlockCholesky<2>;
template class BlockCholesky<3>;

}  // namespace rfidslam::graph::detail
