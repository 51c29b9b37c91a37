#include "normal_equations.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

#include "block_cholesky.hpp"
#include "rfidslam/graph/edge_errors.hpp"

namespace rfidslam::graph::detail {
namespace {

// A D entry below this fraction of the largest one means H is numerically singular.
constexpr double kSingularPivot = 1e-13;
// LM's diag(H) scaling is clamped into this range (as Ceres does).
constexpr double kMinDiagonal = 1e-6;
constexpr double kMaxDiagonal = 1e32;

class LdltFactorization final : public Factorization {
 public:
  void analyze(const SparseMatrix& H) override { ldlt_.analyzePattern(H); }
  bool factorize(const SparseMatrix& H) override {
    ldlt_.factorize(H);
    if (ldlt_.info() != Eigen::Success) return false;
    const Eigen::VectorXd& D = ldlt_.vectorD();
    return D.size() == 0 || D.minCoeff() > kSingularPivot * D.cwiseAbs().maxCoeff();
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const override { return ldlt_.solve(b); }
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const override { return ldlt_.solve(B); }

 private:
  // H is assembled already in a block-AMD order: no permutation, no copy of H per factorise.
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Upper, Eigen::NaturalOrdering<int>> ldlt_;
};

class CholmodFactorization final : public Factorization {
 public:
  CholmodFactorization() {
    llt_.cholmod().nmethods = 1;  // keep the block-AMD order H was assembled in
    llt_.cholmod().method[0].ordering = CHOLMOD_NATURAL;
  }
  void analyze(const SparseMatrix& H) override { llt_.analyzePattern(H); }
  bool factorize(const SparseMatrix& H) override {
    llt_.factorize(H);
    return llt_.info() == Eigen::Success;
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const override { return llt_.solve(b); }
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const override { return llt_.solve(B); }

 private:
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Upper> llt_;
};

// The 3 x 3 (or 2 x 2) block LDL^T of block_cholesky.hpp, for graphs whose blocks all have one size.
template <int B>
class BlockFactorization final : public Factorization {
 public:
  void analyze(const SparseMatrix& H) override { ldlt_.analyze(H); }
  bool factorize(const SparseMatrix& H) override { return ldlt_.factorize(H, kSingularPivot); }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const override {
    Eigen::VectorXd x = b;
    ldlt_.solve_in_place(x.data());
    return x;
  }
  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const override {
    Eigen::MatrixXd X = rhs;
    for (Eigen::Index j = 0; j < X.cols(); ++j) ldlt_.solve_in_place(X.col(j).data());
    return X;
  }

 private:
  BlockCholesky<B> ldlt_;
};

template <int R, int C, typename M>
void add_block(double* values, const std::array<int, 3>& columns, const M& m) {
  for (int c = 0; c < C; ++c) {
    double* column = values + columns[static_cast<std::size_t>(c)];
    for (int r = 0; r < R; ++r) column[r] += m(r, c);
  }
}

// m is evaluated once into a fixed-size matrix (a lazy product would be recomputed per entry).
template <int N>
void add_upper(double* values, const std::array<int, 3>& columns, const Eigen::Matrix<double, N, N>& m) {
  for (int c = 0; c < N; ++c) {
    double* column = values + columns[static_cast<std::size_t>(c)];
    for (int r = 0; r <= c; ++r) column[r] += m(r, c);
  }
}

int to_int(std::size_t v) { return static_cast<int>(v); }
std::size_t to_size(int v) { return static_cast<std::size_t>(v); }

// Fill-reducing order of the block graph (symmetric pattern, both triangles stored), new ->
// old: CHOLMOD's AMD, or its nested dissection (NESDIS, METIS-based) when that needs fewer
// factorisation flops. NESDIS costs ~3.6 us per block (36 ms on city10000, AMD 5 ms) and saves
// a quarter of the flops on dense, city-like graphs (city10000: 98 M scalar flops with Eigen's
// AMD -> 72 M), nothing on corridors (ais2klinik); it is tried only when AMD's block flops per
// block exceed kTryNestedDissection, where ~7 factorisations repay it (docs/benchmarks.md).
constexpr double kTryNestedDissection = 150.0;

std::vector<int> fill_reducing_order(SparseMatrix& pattern) {
  const int n = static_cast<int>(pattern.rows());
  std::vector<int> order(to_size(n));
  std::iota(order.begin(), order.end(), 0);
  if (n < 2) return order;
  cholmod_sparse A{};
  A.nrow = A.ncol = to_size(n);
  A.nzmax = to_size(static_cast<int>(pattern.nonZeros()));
  A.p = pattern.outerIndexPtr();
  A.i = pattern.innerIndexPtr();
  A.stype = 1;  // the upper triangle is read
  A.itype = CHOLMOD_INT;
  A.xtype = CHOLMOD_PATTERN;
  A.dtype = CHOLMOD_DOUBLE;
  A.sorted = 1;
  A.packed = 1;
  double best_flops = std::numeric_limits<double>::infinity();
  for (const int method : {CHOLMOD_AMD, CHOLMOD_NESDIS}) {
    if (method == CHOLMOD_NESDIS && best_flops <= kTryNestedDissection * n) break;
    cholmod_common common;
    cholmod_start(&common);
    common.nmethods = 1;
    common.method[0].ordering = method;
    common.supernodal = CHOLMOD_SIMPLICIAL;
    common.postorder = 1;
    cholmod_factor* L = cholmod_analyze(&A, &common);
    if (L != nullptr && common.status == CHOLMOD_OK && common.fl < best_flops) {
      best_flops = common.fl;
      const int* perm = static_cast<const int*>(L->Perm);
      std::copy(perm, perm + n, order.begin());
    }
    cholmod_free_factor(&L, &common);
    cholmod_finish(&common);
  }
  if (!std::isfinite(best_flops)) {  // CHOLMOD failed (out of memory): Eigen's AMD
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> amd(n);
    Eigen::AMDOrdering<int>()(pattern, amd);
    for (int k = 0; k < n; ++k) order[to_size(k)] = amd.indices()(k);
  }
  return order;
}

}  // namespace

std::unique_ptr<Factorization> make_factorization(LinearSolverType type, const SparseMatrix& H,
                                                  const std::vector<int>& block_sizes) {
  if (type == LinearSolverType::kCholmodSupernodal) return std::make_unique<CholmodFactorization>();
  if (type == LinearSolverType::kBlockCholesky && !block_sizes.empty()) {
    const bool uniform = std::all_of(block_sizes.begin(), block_sizes.end(),
                                     [&](int b) { return b == block_sizes.front(); });
    if (uniform && block_sizes.front() == 3 && BlockCholesky<3>::fits(H)) {
      return std::make_unique<BlockFactorization<3>>();
    }
    if (uniform && block_sizes.front() == 2 && BlockCholesky<2>::fits(H)) {
      return std::make_unique<BlockFactorization<2>>();
    }
  }
  return std::make_unique<LdltFactorization>();  // mixed pose and point blocks
}

NormalEquations::NormalEquations(const PoseGraph& graph, const Gauge& gauge,
                                 bool translation_only, const RobustKernel& kernel,
                                 LinearSolverType solver)
    : translation_only_(translation_only),
      kernel_(kernel),
      pose_dim_(translation_only ? 2 : 3) {
  assign_blocks(graph, gauge);
  build_pattern();
  factorization_ = make_factorization(solver, H_, size_);
  b_.setZero(dim_);
}

// Blocks for free vertices, then a fill-reducing order computed by AMD on the block graph
// (a third of the size of the scalar graph for poses, and every block stays contiguous).
void NormalEquations::assign_blocks(const PoseGraph& graph, const Gauge& gauge) {
  int blocks = 0;
  std::vector<int> block_size;
  pose_block_.assign(graph.poses().size(), -1);
  point_block_.assign(graph.points().size(), -1);
  for (std::size_t k = 0; k < graph.poses().size(); ++k) {
    if (is_fixed(graph, gauge, {VertexRef::Kind::kPose, k})) continue;
    pose_block_[k] = blocks++;
    block_size.push_back(pose_dim_);
  }
  for (std::size_t k = 0; k < graph.points().size(); ++k) {
    if (is_fixed(graph, gauge, {VertexRef::Kind::kPoint, k})) continue;
    point_block_[k] = blocks++;
    block_size.push_back(2);
  }
  auto make_slots = [&](VertexId a, VertexId b, bool robust) {
    const VertexRef ra = *graph.find(a);
    const VertexRef rb = *graph.find(b);
    EdgeSlots s;
    s.vi = to_int(ra.index);
    s.vj = to_int(rb.index);
    s.bi = ra.kind == VertexRef::Kind::kPose ? pose_block_[ra.index] : point_block_[ra.index];
    s.bj = rb.kind == VertexRef::Kind::kPose ? pose_block_[rb.index] : point_block_[rb.index];
    s.robust = robust;
    return s;
  };
  for (const PoseEdge& e : graph.pose_edges()) {
    pose_edges_.push_back(make_slots(e.from, e.to, kernel_applies(kernel_, is_sequential(e))));
    measurement_rotation_t_.push_back(e.measurement.rotation().transpose());
  }
  for (const PosePointEdge& e : graph.pose_point_edges()) {
    pose_point_edges_.push_back(make_slots(e.pose, e.point, true));
  }
  for (const PointEdge& e : graph.point_edges()) {
    point_edges_.push_back(make_slots(e.from, e.to, true));
  }

  // AMD on the block adjacency pattern.
  std::vector<Eigen::Triplet<double, int>> triplets;
  for (int b = 0; b < blocks; ++b) triplets.emplace_back(b, b, 1.0);
  for (const auto* list : {&pose_edges_, &pose_point_edges_, &point_edges_}) {
    for (const EdgeSlots& s : *list) {
      if (s.bi < 0 || s.bj < 0 || s.bi == s.bj) continue;
      triplets.emplace_back(s.bi, s.bj, 1.0);
      triplets.emplace_back(s.bj, s.bi, 1.0);
    }
  }
  SparseMatrix pattern(blocks, blocks);
  pattern.setFromTriplets(triplets.begin(), triplets.end());
  const std::vector<int> order = fill_reducing_order(pattern);  // new -> old
  std::vector<int> new_of_old(to_size(blocks));
  for (int k = 0; k < blocks; ++k) new_of_old[to_size(order[to_size(k)])] = k;

  auto rename = [&](int& b) { b = b < 0 ? -1 : new_of_old[to_size(b)]; };
  std::for_each(pose_block_.begin(), pose_block_.end(), rename);
  std::for_each(point_block_.begin(), point_block_.end(), rename);
  for (auto* list : {&pose_edges_, &pose_point_edges_, &point_edges_}) {
    for (EdgeSlots& s : *list) {
      rename(s.bi);
      rename(s.bj);
    }
  }
  size_.assign(to_size(blocks), 0);
  for (int old = 0; old < blocks; ++old) size_[to_size(new_of_old[to_size(old)])] = block_size[to_size(old)];
  offset_.assign(to_size(blocks), 0);
  dim_ = 0;
  for (int b = 0; b < blocks; ++b) {
    offset_[to_size(b)] = dim_;
    dim_ += size_[to_size(b)];
  }
}

// Upper-triangular CSC pattern. Block column c holds the row blocks r < c adjacent to it, in
// increasing order, then its own diagonal block's upper triangle; each block's rows stay
// contiguous, so an edge's block column k starts at one stored index.
void NormalEquations::build_pattern() {
  const std::size_t blocks = size_.size();
  std::vector<std::pair<int, int>> pairs;  // (column block, row block), row < column
  for (const auto* list : {&pose_edges_, &pose_point_edges_, &point_edges_}) {
    for (const EdgeSlots& s : *list) {
      if (s.bi < 0 || s.bj < 0 || s.bi == s.bj) continue;
      pairs.emplace_back(std::max(s.bi, s.bj), std::min(s.bi, s.bj));
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());

  std::vector<std::size_t> first(blocks + 1, 0);  // pairs of column block c: [first[c], first[c+1])
  for (const auto& p : pairs) ++first[to_size(p.first) + 1];
  std::partial_sum(first.begin(), first.end(), first.begin());

  std::vector<int> above(blocks, 0);  // rows above the diagonal block in block column c
  for (const auto& p : pairs) above[to_size(p.first)] += size_[to_size(p.second)];

  H_ = SparseMatrix(dim_, dim_);
  std::size_t nnz = 0;
  for (std::size_t c = 0; c < blocks; ++c) {
    const std::size_t n = to_size(size_[c]);
    nnz += n * to_size(above[c]) + n * (n + 1) / 2;
  }
  H_.resizeNonZeros(static_cast<Eigen::Index>(nnz));
  int* outer = H_.outerIndexPtr();
  int* inner = H_.innerIndexPtr();
  int position = 0;
  for (std::size_t c = 0; c < blocks; ++c) {
    for (int k = 0; k < size_[c]; ++k) {
      outer[offset_[c] + k] = position;
      for (std::size_t q = first[c]; q < first[c + 1]; ++q) {
        const std::size_t r = to_size(pairs[q].second);
        for (int i = 0; i < size_[r]; ++i) inner[position++] = offset_[r] + i;
      }
      for (int i = 0; i <= k; ++i) inner[position++] = offset_[c] + i;
    }
  }
  outer[dim_] = position;

  // Locate each edge's blocks. Row position of block r within block column c:
  auto row_position = [&](int c, int r) {
    int pos = 0;
    for (std::size_t q = first[to_size(c)]; q < first[to_size(c) + 1]; ++q) {
      if (pairs[q].second == r) return pos;
      pos += size_[to_size(pairs[q].second)];
    }
    return pos;  // r == c: the diagonal block comes after every row block above it
  };
  auto columns = [&](int c, int r) {
    std::array<int, 3> cols{};
    const int pos = row_position(c, r);
    for (int k = 0; k < size_[to_size(c)]; ++k) cols[to_size(k)] = outer[offset_[to_size(c)] + k] + pos;
    return cols;
  };
  for (auto* list : {&pose_edges_, &pose_point_edges_, &point_edges_}) {
    for (EdgeSlots& s : *list) {
      if (s.bi >= 0) s.ii = columns(s.bi, s.bi);
      if (s.bj >= 0) s.jj = columns(s.bj, s.bj);
      if (s.bi >= 0 && s.bj >= 0 && s.bi != s.bj) {
        s.ij = columns(std::max(s.bi, s.bj), std::min(s.bi, s.bj));
      }
    }
  }
  diagonal_.setZero(dim_);
}

Evaluation NormalEquations::evaluate(const PoseGraph& graph) const {
  Evaluation ev;
  const auto& poses = graph.poses();
  const auto& points = graph.points();
  auto add = [&](double c, bool robust) {
    ev.chi2 += c;
    ev.cost += robust ? evaluate_kernel(kernel_, c).rho : c;
  };
  for (std::size_t k = 0; k < pose_edges_.size(); ++k) {
    const PoseEdge& e = graph.pose_edges()[k];
    const EdgeSlots& s = pose_edges_[k];
    const Vec3 r = pose_edge_error(poses[to_size(s.vi)].pose, poses[to_size(s.vj)].pose,
                                   e.measurement, measurement_rotation_t_[k], nullptr, nullptr);
    add(r.dot(e.information * r), s.robust);
  }
  for (std::size_t k = 0; k < pose_point_edges_.size(); ++k) {
    const PosePointEdge& e = graph.pose_point_edges()[k];
    const EdgeSlots& s = pose_point_edges_[k];
    const Vec2 r = pose_point_edge_error(poses[to_size(s.vi)].pose, points[to_size(s.vj)].position,
                                         e.measurement);
    add(r.dot(e.information * r), s.robust);
  }
  for (std::size_t k = 0; k < point_edges_.size(); ++k) {
    const PointEdge& e = graph.point_edges()[k];
    const EdgeSlots& s = point_edges_[k];
    const Vec2 r = point_edge_error(points[to_size(s.vi)].position, points[to_size(s.vj)].position,
                                    e.measurement);
    add(r.dot(e.information * r), s.robust);
  }
  return ev;
}

Evaluation NormalEquations::linearize(const PoseGraph& graph) {
  lambda_ = 0.0;
  const Evaluation ev = translation_only_ ? linearize_impl<2>(graph) : linearize_impl<3>(graph);
  const int* outer = H_.outerIndexPtr();
  for (int i = 0; i < dim_; ++i) diagonal_(i) = H_.valuePtr()[outer[i + 1] - 1];
  return ev;
}

// P: variables per pose (3, or 2 in translation-only mode: the Jacobians' first P columns).
template <int P>
Evaluation NormalEquations::linearize_impl(const PoseGraph& graph) {
  std::fill(H_.valuePtr(), H_.valuePtr() + H_.nonZeros(), 0.0);
  b_.setZero();
  double* values = H_.valuePtr();
  Evaluation ev;
  const auto& poses = graph.poses();
  const auto& points = graph.points();
  auto weight = [&](double c, bool robust) {
    ev.chi2 += c;
    if (!robust) {
      ev.cost += c;
      return 1.0;
    }
    const KernelValue kv = evaluate_kernel(kernel_, c);
    ev.cost += kv.rho;
    return kv.weight;
  };

  for (std::size_t k = 0; k < pose_edges_.size(); ++k) {
    const PoseEdge& e = graph.pose_edges()[k];
    const EdgeSlots& s = pose_edges_[k];
    Mat3 J_i;
    Mat3 J_j;
    const Vec3 r = pose_edge_error(poses[to_size(s.vi)].pose, poses[to_size(s.vj)].pose,
                                   e.measurement, measurement_rotation_t_[k], &J_i, &J_j);
    const Vec3 Omega_r = e.information * r;
    const double w = weight(r.dot(Omega_r), s.robust);
    const Mat3 W = w * e.information;
    // pose_edge_error's Jacobians have the structure J_i = -J_j + u e3^T (u = (J_i(0:1, 2), 0),
    // e3 the yaw axis), so with M = J_j^T W J_j, q = J_j^T W u, c = u^T W u, g = J_j^T W r:
    //   H_jj = M,  H_ij = J_i^T W J_j = -M + e3 q^T,  H_ii = M - q e3^T - e3 q^T + c e3 e3^T,
    //   b_j = -g,  b_i = g - (u^T W r) e3:
    // about half the flops of the five general 3 x 3 products.
    const Mat3 M = J_j.transpose() * (W * J_j);
    const Vec2 u = J_i.template block<2, 1>(0, 2);
    const Vec3 Wu = W.template leftCols<2>() * u;
    const Vec3 q = J_j.transpose() * Wu;
    const Vec3 Wr = w * Omega_r;
    const Vec3 g = J_j.transpose() * Wr;
    if (s.bi >= 0) {
      Mat3 H_ii = M;
      H_ii.row(2) -= q.transpose();
      H_ii.col(2) -= q;
      H_ii(2, 2) += u.dot(Wu.template head<2>());
      Vec3 b_i = g;
      b_i(2) -= u.dot(Wr.template head<2>());
      add_upper<P>(values, s.ii, Eigen::Matrix<double, P, P>(H_ii.template topLeftCorner<P, P>()));
      b_.template segment<P>(offset_[to_size(s.bi)]) += b_i.template head<P>();
    }
    if (s.bj >= 0) {
      add_upper<P>(values, s.jj, Eigen::Matrix<double, P, P>(M.template topLeftCorner<P, P>()));
      b_.template segment<P>(offset_[to_size(s.bj)]) -= g.template head<P>();
    }
    if (s.bi >= 0 && s.bj >= 0 && s.bi != s.bj) {
      Mat3 H_ij3 = -M;
      H_ij3.row(2) += q.transpose();
      const Eigen::Matrix<double, P, P> H_ij = H_ij3.template topLeftCorner<P, P>();
      if (s.bi < s.bj) {
        add_block<P, P>(values, s.ij, H_ij);
      } else {
        add_block<P, P>(values, s.ij, H_ij.transpose());
      }
    }
  }

  for (std::size_t k = 0; k < pose_point_edges_.size(); ++k) {
    const PosePointEdge& e = graph.pose_point_edges()[k];
    const EdgeSlots& s = pose_point_edges_[k];
    Mat23 J_x;
    Mat2 J_p;
    const Vec2 r = pose_point_edge_error(poses[to_size(s.vi)].pose, points[to_size(s.vj)].position,
                                         e.measurement, &J_x, &J_p);
    const Mat2 W = weight(r.dot(e.information * r), s.robust) * e.information;
    const Eigen::Matrix<double, P, 2> JtW_x = J_x.template leftCols<P>().transpose() * W;
    const Mat2 JtW_p = J_p.transpose() * W;
    if (s.bi >= 0) {
      add_upper<P>(values, s.ii, JtW_x * J_x.template leftCols<P>());
      b_.template segment<P>(offset_[to_size(s.bi)]) -= JtW_x * r;
    }
    if (s.bj >= 0) {
      add_upper<2>(values, s.jj, JtW_p * J_p);
      b_.template segment<2>(offset_[to_size(s.bj)]) -= JtW_p * r;
    }
    if (s.bi >= 0 && s.bj >= 0) {
      const Eigen::Matrix<double, P, 2> H_xp = JtW_x * J_p;
      if (s.bi < s.bj) {
        add_block<P, 2>(values, s.ij, H_xp);
      } else {
        add_block<2, P>(values, s.ij, H_xp.transpose());
      }
    }
  }

  for (std::size_t k = 0; k < point_edges_.size(); ++k) {
    const PointEdge& e = graph.point_edges()[k];
    const EdgeSlots& s = point_edges_[k];
    const Vec2 r = point_edge_error(points[to_size(s.vi)].position, points[to_size(s.vj)].position,
                                    e.measurement);
    const Mat2 W = weight(r.dot(e.information * r), s.robust) * e.information;
    const Vec2 Wr = W * r;  // J_i = -I, J_j = I
    if (s.bi >= 0) {
      add_upper<2>(values, s.ii, W);
      b_.segment<2>(offset_[to_size(s.bi)]) += Wr;
    }
    if (s.bj >= 0) {
      add_upper<2>(values, s.jj, W);
      b_.segment<2>(offset_[to_size(s.bj)]) -= Wr;
    }
    if (s.bi >= 0 && s.bj >= 0 && s.bi != s.bj) {
      const Mat2 minus_W = -W;
      if (s.bi < s.bj) {
        add_block<2, 2>(values, s.ij, minus_W);
      } else {
        add_block<2, 2>(values, s.ij, minus_W.transpose());
      }
    }
  }
  return ev;
}

bool NormalEquations::factorize(double lambda) {
  if (dim_ == 0) return true;
  lambda_ = lambda;
  double* values = H_.valuePtr();
  const int* outer = H_.outerIndexPtr();
  for (int i = 0; i < dim_; ++i) {
    const double d = diagonal_(i);
    const double scale =
        uniform_damping_ > 0.0 ? uniform_damping_ : std::clamp(d, kMinDiagonal, kMaxDiagonal);
    values[outer[i + 1] - 1] = d + lambda * scale;
  }
  if (!analyzed_) {
    factorization_->analyze(H_);
    analyzed_ = true;
  }
  return factorization_->factorize(H_);
}

Eigen::VectorXd NormalEquations::damping_diagonal() const {
  if (uniform_damping_ > 0.0) return Eigen::VectorXd::Constant(dim_, uniform_damping_);
  return diagonal_.cwiseMax(kMinDiagonal).cwiseMin(kMaxDiagonal);
}

Eigen::VectorXd NormalEquations::hessian_times(const Eigen::VectorXd& v) const {
  assert(lambda_ == 0.0 && "hessian_times needs the undamped H");
  return H_.selfadjointView<Eigen::Upper>() * v;
}

void NormalEquations::apply(PoseGraph& graph, const Eigen::VectorXd& dx) const {
  auto& poses = graph.poses();
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const int o = block_offset(pose_block_[k]);
    if (o < 0) continue;
    const Pose2& X = poses[k].pose;
    const double dyaw = translation_only_ ? 0.0 : dx(o + 2);
    poses[k].pose = Pose2(X.x() + dx(o), X.y() + dx(o + 1), X.yaw() + dyaw);
  }
  auto& points = graph.points();
  for (std::size_t k = 0; k < points.size(); ++k) {
    const int o = block_offset(point_block_[k]);
    if (o >= 0) points[k].position += dx.segment<2>(o);
  }
}

double NormalEquations::state_norm(const PoseGraph& graph) const {
  double sum = 0.0;
  for (std::size_t k = 0; k < graph.poses().size(); ++k) {
    if (pose_block_[k] < 0) continue;
    const Vec3 v = graph.poses()[k].pose.vector();
    sum += translation_only_ ? v.head<2>().squaredNorm() : v.squaredNorm();
  }
  for (std::size_t k = 0; k < graph.points().size(); ++k) {
    if (point_block_[k] >= 0) sum += graph.points()[k].position.squaredNorm();
  }
  return std::sqrt(sum);
}

}  // namespace rfidslam::graph::detail
