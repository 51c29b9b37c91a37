// k-NN loop-closure classifier on a nanoflann k-d tree (Vorst & Zell 2010, Eq. 7-8).
#include "rfidslam/fingerprints/knn.hpp"

#include <algorithm>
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

}  // namespace

/// The rows and the k-d tree over them; lives behind a pointer so its address is stable.
struct KnnClassifier::Tree {
  Tree(FeatureMatrix rows, const std::vector<std::uint8_t>& positive)
      : features(std::move(rows)), fixed_adaptor{&features}, dynamic_adaptor{&features} {
    const nanoflann::KDTreeSingleIndexAdaptorParams params(16);
    if (features.dim == std::size_t(kFixedDim)) {
      fixed = std::make_unique<IndexOf<kFixedDim>>(kFixedDim, fixed_adaptor, params);
    } else {
      dynamic = std::make_unique<IndexOf<-1>>(int(features.dim), dynamic_adaptor, params);
    }
    store_in_tree_order(positive);
  }

  /// Moves the rows into the tree's leaf order (row k = the tree's k-th point) and lets the
  /// tree index them by position, so that a leaf's points are contiguous in memory (session 8:
  /// they were scattered over the whole matrix). The same points in the same nodes, visited in
  /// the same order: the same neighbours, distances and ties as before.
  void store_in_tree_order(const std::vector<std::uint8_t>& positive) {
    std::vector<std::uint32_t>& slots = fixed ? fixed->vAcc : dynamic->vAcc;
    order.assign(slots.begin(), slots.end());
    const std::size_t dim = features.dim;
    std::vector<double> sorted(features.values.size());
    positive_in_order.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
      std::copy_n(features.values.begin() + std::ptrdiff_t(order[k] * dim), dim,
                  sorted.begin() + std::ptrdiff_t(k * dim));
      positive_in_order[k] = positive[order[k]];
      slots[k] = std::uint32_t(k);
    }
    features.values = std::move(sorted);
    position.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) position[order[k]] = std::uint32_t(k);
  }

  /// Up to count nearest tree rows of query into index / dist_sq; returns how many.
  std::size_t search(const double* query, std::size_t count, std::uint32_t* index,
                     double* dist_sq) const {
    return fixed ? fixed->knnSearch(query, count, index, dist_sq)
                 : dynamic->knnSearch(query, count, index, dist_sq);
  }

  FeatureMatrix features;  ///< in tree order
  Adaptor<kFixedDim> fixed_adaptor;
  Adaptor<-1> dynamic_adaptor;
  std::unique_ptr<IndexOf<kFixedDim>> fixed;  ///< when the dimension is kFixedDim
  std::unique_ptr<IndexOf<-1>> dynamic;       ///< otherwise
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

std::size_t KnnClassifier::dim() const { return tree_->features.dim; }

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

double KnnClassifier::posterior_without(std::size_t i) const {
  const std::vector<Neighbour> nn = neighbours(tree_->features.row(tree_->position.at(i)), k_ + 1);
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
