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

  explicit Tree(FeatureMatrix rows)
      : features(std::move(rows)),
        adaptor{&features},
        index(static_cast<int>(features.dim), adaptor,
              nanoflann::KDTreeSingleIndexAdaptorParams(16)) {}

  FeatureMatrix features;
  Adaptor adaptor;
  Index index;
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
  tree_ = std::make_unique<Tree>(std::move(features));
}

KnnClassifier::~KnnClassifier() = default;
KnnClassifier::KnnClassifier(KnnClassifier&&) noexcept = default;
KnnClassifier& KnnClassifier::operator=(KnnClassifier&&) noexcept = default;

std::size_t KnnClassifier::dim() const { return tree_->features.dim; }
const FeatureMatrix& KnnClassifier::features() const { return tree_->features; }

std::vector<Neighbour> KnnClassifier::neighbours(std::span<const double> query,
                                                 std::size_t count) const {
  if (query.size() != dim()) throw std::invalid_argument("KnnClassifier: query dimension differs");
  count = std::min(count, size());
  std::vector<std::uint32_t> index(count);
  std::vector<double> dist_sq(count);
  const std::size_t found = tree_->index.knnSearch(query.data(), count, index.data(),
                                                   dist_sq.data());
  std::vector<Neighbour> out(found);
  for (std::size_t n = 0; n < found; ++n) out[n] = {index[n], dist_sq[n]};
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
  for (std::size_t n = 0; n < found; ++n) positives += positive_[index[n]];
  return double(positives) / double(found);  // Eq. (8)
}

double KnnClassifier::posterior_without(std::size_t i) const {
  const std::vector<Neighbour> nn = neighbours(tree_->features.row(i), k_ + 1);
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
