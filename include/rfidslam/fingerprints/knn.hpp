// k-nearest-neighbour loop-closure classifier (Vorst & Zell 2010, Eq. 7-8) on a nanoflann
// k-d tree over the scaled training features: posterior p = share of LC+ among k neighbours.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "rfidslam/fingerprints/features.hpp"

namespace rfidslam::fingerprints {

/// A neighbour: training row and squared Euclidean distance.
struct Neighbour {
  std::size_t index = 0;
  double distance_sq = 0.0;
};

class KnnClassifier {
 public:
  /// Keeps a copy of the training rows. Throws std::invalid_argument if they are empty, the
  /// label count differs, or k is 0. With fewer than k rows, all rows are the neighbours.
  KnnClassifier(FeatureMatrix features, std::vector<std::uint8_t> positive, std::size_t k);
  ~KnnClassifier();
  KnnClassifier(KnnClassifier&&) noexcept;
  KnnClassifier& operator=(KnnClassifier&&) noexcept;

  /// The k nearest rows, nearest first (count = min(k, size)).
  std::vector<Neighbour> neighbours(std::span<const double> query, std::size_t count) const;
  /// Eq. (8): share of LC+ among the k nearest rows.
  double posterior(std::span<const double> query) const;
  /// True only if posterior(query) < cut, decided without the k-nearest search where the
  /// labels around the query allow (an LC- radius holding too few LC+ rows, session 10); false
  /// says nothing. Exact: whatever the ties among the neighbours.
  bool surely_below(std::span<const double> query, double cut) const;
  /// Leave-one-out posterior of training row i (its own row is not its neighbour).
  double posterior_without(std::size_t i) const;

  std::size_t k() const { return k_; }
  std::size_t size() const { return positive_.size(); }
  std::size_t dim() const;

 private:
  struct Tree;  // owns the rows, so that moving the classifier keeps the tree valid
  std::vector<std::uint8_t> positive_;
  std::size_t k_ = 0;
  std::unique_ptr<Tree> tree_;
};

}  // namespace rfidslam::fingerprints
