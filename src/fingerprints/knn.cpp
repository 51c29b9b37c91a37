// k-NN loop-closure classifier on a nanoflann k-d tree (Vorst & Zell 2010, Eq. 7-8).
#include "rfidslam/fingerprints/knn.hpp"

#include <algorithm>
#include <stdexcept>

#include <nanoflann.hpp>

namespace rfidslam::fingerprints {

/// The rows and the k-d tree over them; lives behind a pointer so its address is stable.
struct KnnClassifier::Tree {
  struct Adaptor {
    const FeatureMatrix* m = nullptr;
    std::size_t kdtree_get_point_count() const { return m->rows(); }
    double kdtree_get_pt(std::size_t i, std::size_t d) const { return m->values[i * m->dim + d]; }
    template <class Box>
    bool kdtree_get_bbox(Box& /*box*/) const {
      return false;
    }
  };
  using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Adaptor>,
                                                    Adaptor, -1, std::uint32_t>;

  Tree(FeatureMatrix rows, const std::vector<std::uint8_t>& positive)
      : features(std::move(rows)),
        adaptor{&features},
        index(static_cast<int>(features.dim), adaptor,
              nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    store_in_tree_order(positive);
  }

  /// Moves the rows into the tree's leaf order (row k = the tree's k-th point) and lets the
  /// tree index them by position, so that a leaf's points are contiguous in memory (session 8:
  /// they were scattered over the whole matrix). The same points in the same nodes, visited in
  /// the same order: the same neighbours, distances and ties as before.
  void store_in_tree_order(const std::vector<std::uint8_t>& positive) {
    order.assign(index.vAcc.begin(), index.vAcc.end());
    const std::size_t dim = features.dim;
    std::vector<double> sorted(features.values.size());
    positive_in_order.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
      std::copy_n(features.values.begin() + std::ptrdiff_t(order[k] * dim), dim,
                  sorted.begin() + std::ptrdiff_t(k * dim));
      positive_in_order[k] = positive[order[k]];
      index.vAcc[k] = std::uint32_t(k);
    }
    features.values = std::move(sorted);
    position.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) position[order[k]] = std::uint32_t(k);
  }

  FeatureMatrix features;  ///< in tree order
  Adaptor adaptor;
  Index index;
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
  const std::size_t found = tree_->index.knnSearch(query.data(), count, index.data(),
                                                   dist_sq.data());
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
  const std::size_t found = tree_->index.knnSearch(query.data(), count, index.data(),
                                                   dist_sq.data());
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
