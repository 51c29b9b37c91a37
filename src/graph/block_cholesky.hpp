// Sparse Cholesky on B x B blocks (private to the graph module): the up-looking algorithm of
// Eigen's SimplicialLDLT run on the block pattern, H = L L^T with dense B x B blocks of L and
// the diagonal blocks factorised by dense Cholesky (triangular solves, no explicit inverses:
// Carlone's INTEL has information eigenvalue ratios of 2e11 within one edge).
//
// Input: the upper triangle of a symmetric matrix in column-major CSC whose pattern is made of
// dense B x B blocks (as NormalEquations assembles it: in block column c, the rows of every
// block above the diagonal, in increasing order, then the diagonal block's upper triangle).
// The matrix is factorised in the order given (the caller orders the blocks). One index
// lookup per 3 x 3 block instead of per entry: on city10000 about 2x faster than SimplicialLDLT
// on the same order (docs/benchmarks.md).
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

namespace rfidslam::graph::detail {

template <int B>
class BlockCholesky {
 public:
  using Block = Eigen::Matrix<double, B, B>;
  using Vector = Eigen::Matrix<double, B, 1>;
  using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

  /// True if H's dimension is a multiple of B and its pattern is made of B x B blocks.
  static bool fits(const SparseMatrix& H);
  /// Block elimination tree and the pattern of L (once per pattern).
  void analyze(const SparseMatrix& H);
  /// Numeric factorisation; false if a pivot block is not positive definite or a pivot is
  /// below `min_relative_pivot` times the largest one.
  bool factorize(const SparseMatrix& H, double min_relative_pivot);
  /// x = H^-1 b (in place).
  void solve_in_place(double* x) const;

 private:
  int blocks_ = 0;
  std::vector<int> above_;         // per block column: row blocks above the diagonal, A's order
  std::vector<int> above_start_;   // above_[above_start_[c] .. above_start_[c + 1])
  std::vector<int> parent_;        // block elimination tree
  std::vector<int> L_start_;       // L's block column i: [L_start_[i], L_start_[i] + L_count_[i])
  std::vector<int> L_count_;
  std::vector<int> L_row_;
  std::vector<Block> L_;
  std::vector<Block> diagonal_;  // lower Cholesky factor of each diagonal block
  // Workspace of factorize().
  std::vector<Block> y_;
  std::vector<int> pattern_, tags_;
};

extern template class BlockCholesky<2>;
extern template class BlockCholesky<3>;

}  // namespace rfidslam::graph::detail
