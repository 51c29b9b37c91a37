// k-NN loop-closure classifier on a nanoflann k-d tree (Vorst & Zell 2010, Eq. 7-8).
#include "rfidslam/fingerprints/knn.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include <nanoflann.hpp>

namespace rfidslam::fingerprints {

namespace {

/// The rows as nanoflann reads them (Dim > 0: the row length known at compile time).
template <int Dim>
struct Adaptor {
  const FeatureMatrix* m = nullptr;
  std::size_t kdtree_get_point_count() const { return m->rows(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const {
    return m->values[i * (Dim > 0 ? std::size_t(Dim) : m->dim) + d];
  }
  template <class Box>
  bool kdtree_get_bbox(Box& /*box*/) const {
    return false;
  }
};

template <int Dim>
using IndexOf = nanoflann::KDTreeSingleIndexAdaptor<
    nanoflann::L2_Simple_Adaptor<double, Adaptor<Dim>>, Adaptor<Dim>, Dim, std::uint32_t>;

/// The feature dimension compiled into the tree's loops: 2 x 4 antennas, the robots' (session
/// 8; the same tree and arithmetic as the run-time dimension, which serves every other).
constexpr int kFixedDim = 8;

/// Counts the rows closer than `radius` (squared, strict: nanoflann adds only points below
/// worstDist()) and stops the search once `limit` are found.
class CountWithin {
 public:
  using DistanceType = double;
  using IndexType = std::uint32_t;
  using CountType = std::size_t;

  CountWithin(double radius, std::size_t limit) : radius_(radius), limit_(limit) {}
  bool addPoint(double /*dist*/, std::uint32_t /*index*/) { return ++count_ < limit_; }
  double worstDist() const { return radius_; }
  bool full() const { return true; }
  std::size_t count() const { return count_; }

 private:
  double radius_;
  std::size_t limit_;
  std::size_t count_ = 0;
};

/// Rows and a k-d tree over them (not movable: the adaptors point at the rows).
struct RowTree {
  explicit RowTree(FeatureMatrix rows)
      : features(std::move(rows)), fixed_adaptor{&features}, dynamic_adaptor{&features} {
    const nanoflann::KDTreeSingleIndexAdaptorParams params(16);
    if (features.dim == std::size_t(kFixedDim)) {
      fixed = std::make_unique<IndexOf<kFixedDim>>(kFixedDim, fixed_adaptor, params);
    } else {
      dynamic = std::make_unique<IndexOf<-1>>(int(features.dim), dynamic_adaptor, params);
    }
  }
  RowTree(const RowTree&) = delete;
  RowTree& operator=(const RowTree&) = delete;

  /// The tree's point k is row slots()[k].
  std::vector<std::uint32_t>& slots() { return fixed ? fixed->vAcc : dynamic->vAcc; }

  /// nanoflann's search with `result` from query (eps > 0: approximate, see its docs).
  template <class Result>
  void find(Result& result, const double* query, float eps) const {
    const nanoflann::SearchParams params(32, eps);
    if (fixed) {
      fixed->findNeighbors(result, query, params);
    } else {
      dynamic->findNeighbors(result, query, params);
    }
  }

  FeatureMatrix features;
  Adaptor<kFixedDim> fixed_adaptor;
  Adaptor<-1> dynamic_adaptor;
  std::unique_ptr<IndexOf<kFixedDim>> fixed;  ///< when the dimension is kFixedDim
  std::unique_ptr<IndexOf<-1>> dynamic;       ///< otherwise
};

/// The rows of m with positive[r] == label.
FeatureMatrix rows_labelled(const FeatureMatrix& m, const std::vector<std::uint8_t>& positive,
                            std::uint8_t label) {
  FeatureMatrix out{.dim = m.dim, .values = {}};
  for (std::size_t r = 0; r < m.rows(); ++r) {
    if (positive[r] != label) continue;
    const std::span<const double> row = m.row(r);
    out.values.insert(out.values.end(), row.begin(), row.end());
  }
  return out;
}

/// Slack of the approximate search for the m-th nearest LC- row in surely_below (nanoflann's
/// eps: a branch is skipped unless (1 + eps) x its distance is below the m-th found): the
/// radius found is that of m real LC- rows, so any slack keeps the answer exact; more slack
/// visits fewer leaves but widens the radius the LC+ rows are counted in. At 10^5 (session
/// 10) eps 0 / 2 / 5 / 30 decided 91.7 / 91.3 / 89.9 / 82.7 % of the pairs; 5 took the least
/// CPU (noisy, load 5-6).
constexpr float kNegativeSearchEps = 5.0f;

}  // namespace

/// The rows and the k-d tree over them, and one tree per label for surely_below; lives behind
/// a pointer so its address is stable.
struct KnnClassifier::Tree {
  Tree(FeatureMatrix rows, const std::vector<std::uint8_t>& positive)
      : negatives(rows_labelled(rows, positive, 0)),
        positives(rows_labelled(rows, positive, 1)),
        all(std::move(rows)) {
    store_in_tree_order(positive);
  }

  /// Moves the rows into the tree's leaf order (row k = the tree's k-th point) and lets the
  /// tree index them by position, so that a leaf's points are contiguous in memory (session 8:
  /// they were scattered over the whole matrix). The same points in the same nodes, visited in
  /// the same order: the same neighbours, distances and ties as before.
  void store_in_tree_order(const std::vector<std::uint8_t>& positive) {
    std::vector<std::uint32_t>& slots = all.slots();
    order.assign(slots.begin(), slots.end());
    const std::size_t dim = all.features.dim;
    std::vector<double> sorted(all.features.values.size());
    positive_in_order.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
      std::copy_n(all.features.values.begin() + std::ptrdiff_t(order[k] * dim), dim,
                  sorted.begin() + std::ptrdiff_t(k * dim));
      positive_in_order[k] = positive[order[k]];
      slots[k] = std::uint32_t(k);
    }
    all.features.values = std::move(sorted);
    position.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) position[order[k]] = std::uint32_t(k);
  }

  /// Up to count nearest tree rows of query into index / dist_sq; returns how many.
  std::size_t search(const double* query, std::size_t count, std::uint32_t* index,
                     double* dist_sq) const {
    return all.fixed ? all.fixed->knnSearch(query, count, index, dist_sq)
                     : all.dynamic->knnSearch(query, count, index, dist_sq);
  }

  RowTree negatives;  ///< the LC- rows
  RowTree positives;  ///< the LC+ rows
  RowTree all;        ///< every row, in tree order
  std::vector<std::uint32_t> order;             ///< tree row k is training row order[k]
  std::vector<std::uint32_t> position;          ///< training row r is tree row position[r]
  std::vector<std::uint8_t> positive_in_order;  ///< labels in tree order
};

KnnClassifier::KnnClassifier(FeatureMatrix features, std::vector<std::uint8_t> positive,
                             std::size_t k)
    : positive_(std::move(positive)), k_(k) {
  if (k == 0) throw std::invalid_argument("KnnClassifier: k must be > 0");
  if (features.rows() == 0) throw std::invalid_argument("KnnClassifier: no training rows");
  if (features.rows() != positive_.size()) {
    throw std::invalid_argument("KnnClassifier: one label per training row required");
  }
  if (features.rows() > std::size_t{0xffffffffu}) {
    throw std::invalid_argument("KnnClassifier: more than 2^32 training rows");
  }
  tree_ = std::make_unique<Tree>(std::move(features), positive_);
}

KnnClassifier::~KnnClassifier() = default;
KnnClassifier::KnnClassifier(KnnClassifier&&) noexcept = default;
KnnClassifier& KnnClassifier::operator=(KnnClassifier&&) noexcept = default;

std::size_t KnnClassifier::dim() const { return tree_->all.features.dim; }

std::vector<Neighbour> KnnClassifier::neighbours(std::span<const double> query,
                                                 std::size_t count) const {
  if (query.size() != dim()) throw std::invalid_argument("KnnClassifier: query dimension differs");
  count = std::min(count, size());
  std::vector<std::uint32_t> index(count);
  std::vector<double> dist_sq(count);
  const std::size_t found = tree_->search(query.data(), count, index.data(), dist_sq.data());
  std::vector<Neighbour> out(found);
  for (std::size_t n = 0; n < found; ++n) out[n] = {tree_->order[index[n]], dist_sq[n]};
  return out;
}

double KnnClassifier::posterior(std::span<const double> query) const {
  if (query.size() != dim()) throw std::invalid_argument("KnnClassifier: query dimension differs");
  // The hot path of candidate classification: per-thread scratch instead of three vectors.
  thread_local std::vector<std::uint32_t> index;
  thread_local std::vector<double> dist_sq;
  const std::size_t count = std::min(k_, size());
  index.resize(count);
  dist_sq.resize(count);
  const std::size_t found = tree_->search(query.data(), count, index.data(), dist_sq.data());
  std::size_t positives = 0;
  for (std::size_t n = 0; n < found; ++n) positives += tree_->positive_in_order[index[n]];
  return double(positives) / double(found);  // Eq. (8)
}

bool KnnClassifier::surely_below(std::span<const double> query, double cut) const {
  if (query.size() != dim()) throw std::invalid_argument("KnnClassifier: query dimension differs");
  if (size() < k_ || !(0.0 < cut)) return false;  // size < k: the posterior divides by size
  // The most LC+ neighbours a posterior below cut can have (posterior() divides the same way).
  std::size_t most = 0;
  while (most < k_ && double(most + 1) / double(k_) < cut) ++most;
  const std::size_t needed = k_ - most;  // LC- neighbours that leave at most `most` LC+
  if (needed == 0) return true;  // cut above 1
  if (tree_->negatives.features.rows() < needed) return false;
  // A radius holding `needed` real LC- rows (approximate search: any such radius will do).
  thread_local std::vector<std::uint32_t> index;
  thread_local std::vector<double> dist_sq;
  index.resize(needed);
  dist_sq.resize(needed);
  nanoflann::KNNResultSet<double, std::uint32_t, std::size_t> nearest(needed);
  nearest.init(index.data(), dist_sq.data());
  tree_->negatives.find(nearest, query.data(), kNegativeSearchEps);
  if (nearest.size() < needed) return false;
  const double radius = dist_sq[needed - 1];
  // Let d_k be the k-th neighbour's distance. If d_k > radius, the k neighbours include every
  // row within the radius, so >= `needed` LC- ones; else they all lie within it, so they hold
  // at most the LC+ rows within it. Either way, whatever the ties: at most `most` LC+ if the
  // radius holds no more than `most` LC+ rows.
  CountWithin within(std::nextafter(radius, std::numeric_limits<double>::infinity()), most + 1);
  tree_->positives.find(within, query.data(), 0.0f);
  return within.count() <= most;
}

double KnnClassifier::posterior_without(std::size_t i) const {
  const std::vector<Neighbour> nn = neighbours(tree_->all.features.row(tree_->position.at(i)), k_ + 1);
  std::size_t positives = 0;
  std::size_t used = 0;
  // Drop row i itself, or (if a duplicate displaced it) the farthest neighbour.
  const auto self = std::find_if(nn.begin(), nn.end(), [&](const Neighbour& n) {
    return n.index == i;
  });
  for (auto it = nn.begin(); it != nn.end(); ++it) {
    if (it == self || (self == nn.end() && it + 1 == nn.end() && nn.size() > k_)) continue;
    positives += positive_[it->index];
    ++used;
  }
  return used == 0 ? 0.0 : double(positives) / double(used);
}

}  // namespace rfidslam::fingerprints
