// Sparse normal equations H dx = b of a PoseGraph (private to the graph module).
//
// The block pattern is built once: one block per free vertex (3 for a pose, or 2 in
// translation-only mode; 2 for a point), ordered by AMD on the block graph, stored as the upper
// triangle of a column-major matrix. Every edge remembers where its blocks live in the value
// array, so each linearisation refills H in place, and the symbolic factorisation is reused.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <memory>
#include <vector>

#include "rfidslam/graph/graph_check.hpp"
#include "rfidslam/graph/optimizer.hpp"
#include "rfidslam/graph/pose_graph.hpp"
#include "rfidslam/graph/robust_kernel.hpp"

namespace rfidslam::graph::detail {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

/// Cost of the graph at an estimate.
struct Evaluation {
  double cost = 0.0;  ///< sum rho(chi2_e)
  double chi2 = 0.0;  ///< sum chi2_e
};

/// Where an edge's Hessian blocks live: the value index where each block column starts.
struct EdgeSlots {
  int vi = 0;  ///< Vertex index of the first end (into poses() or points())
  int vj = 0;  ///< Vertex index of the second end
  int bi = -1;  ///< Block of the first end, -1 when fixed
  int bj = -1;
  std::array<int, 3> ii{};  ///< Diagonal block of i
  std::array<int, 3> jj{};  ///< Diagonal block of j
  std::array<int, 3> ij{};  ///< Off-diagonal block, stored in the later block's columns
  bool robust = true;       ///< Robust kernel applies to this edge
};

/// Sparse Cholesky factorisation with the symbolic step done once.
class Factorization {
 public:
  virtual ~Factorization() = default;
  virtual void analyze(const SparseMatrix& H) = 0;
  /// Numeric factorisation; false when H is singular or not positive definite.
  virtual bool factorize(const SparseMatrix& H) = 0;
  virtual Eigen::VectorXd solve(const Eigen::VectorXd& b) const = 0;
  virtual Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const = 0;
};
/// kBlockCholesky falls back to Eigen's SimplicialLDLT unless every block has the same size 2 or 3.
std::unique_ptr<Factorization> make_factorization(LinearSolverType type, const SparseMatrix& H,
                                                  const std::vector<int>& block_sizes);

class NormalEquations {
 public:
  NormalEquations(const PoseGraph& graph, const Gauge& gauge, bool translation_only,
                  const RobustKernel& kernel, LinearSolverType solver);

  int dimension() const { return dim_; }
  /// Cost and chi2 at the graph's estimate.
  Evaluation evaluate(const PoseGraph& graph) const;
  /// Fills H = J^T W J and b = -J^T W e at the graph's estimate; returns the cost there.
  Evaluation linearize(const PoseGraph& graph);
  /// Factorises H + lambda * D; false if singular. D is diag(H) clamped to [1e-6, 1e32]
  /// (Marquardt), or c I after use_uniform_damping(c) (Levenberg).
  bool factorize(double lambda = 0.0);
  void use_uniform_damping(double c) { uniform_damping_ = c; }
  /// The largest diagonal entry of H at the last linearisation.
  double max_diagonal() const { return dim_ > 0 ? diagonal_.maxCoeff() : 0.0; }
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const { return factorization_->solve(rhs); }
  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const { return factorization_->solve(rhs); }
  const Eigen::VectorXd& b() const { return b_; }
  /// LM's damping scale D (see factorize()).
  Eigen::VectorXd damping_diagonal() const;
  /// H v, with H as last factorised with lambda = 0 (dog-leg; LM never needs it).
  Eigen::VectorXd hessian_times(const Eigen::VectorXd& v) const;
  /// x <- x (+) dx for every free vertex (yaw wrapped).
  void apply(PoseGraph& graph, const Eigen::VectorXd& dx) const;
  /// |x| over the free variables, for the step-size test.
  double state_norm(const PoseGraph& graph) const;

  /// First variable of a vertex, or -1 when it is fixed.
  int offset_of_pose(std::size_t k) const { return block_offset(pose_block_[k]); }
  int offset_of_point(std::size_t k) const { return block_offset(point_block_[k]); }
  const SparseMatrix& hessian() const { return H_; }

 private:
  int block_offset(int block) const { return block < 0 ? -1 : offset_[block]; }
  void assign_blocks(const PoseGraph& graph, const Gauge& gauge);
  void build_pattern();
  void locate_slots();
  template <int P>
  Evaluation linearize_impl(const PoseGraph& graph);

  bool translation_only_ = false;
  RobustKernel kernel_;
  int pose_dim_ = 3;
  std::vector<int> pose_block_, point_block_;  // block of each vertex, -1 when fixed
  std::vector<int> offset_, size_;              // per block, in elimination order
  int dim_ = 0;
  std::vector<EdgeSlots> pose_edges_, pose_point_edges_, point_edges_;
  std::vector<Mat2> measurement_rotation_t_;  // per pose edge: R_z^T (constant)
  SparseMatrix H_;
  Eigen::VectorXd b_;
  Eigen::VectorXd diagonal_;  // undamped diagonal of H
  std::unique_ptr<Factorization> factorization_;
  bool analyzed_ = false;
  double lambda_ = 0.0;  // damping of the last factorisation
  double uniform_damping_ = 0.0;  // > 0: D = uniform_damping_ * I
};

}  // namespace rfidslam::graph::detail
