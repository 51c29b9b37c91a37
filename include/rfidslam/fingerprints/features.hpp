// Pair features of two combined fingerprints (Vorst & Zell 2010, Eq. 4-5): per antenna the
// cosine similarity and log(|union of tag ids| + 1), 2A values; and their scaling to [-1, 1].
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "rfidslam/fingerprints/fingerprint.hpp"

namespace rfidslam::fingerprints {

/// Cosine similarity of two sparse vectors, Eq. (5); 0 when either is empty. Equal (bitwise)
/// to sparse_dot(a, b) / (norm(a) * norm(b)) for non-empty a and b.
double cosine_similarity(const SparseCounts& a, const SparseCounts& b);

/// Dot product of two sparse vectors (sum over common tags, in tag order).
double sparse_dot(const SparseCounts& a, const SparseCounts& b);

/// Euclidean norm of a sparse vector's weights.
double norm(const SparseCounts& a);

/// Number of tag ids present in a or b.
std::size_t union_size(const SparseCounts& a, const SparseCounts& b);

/// Writes m(g_i, g_j) = (cos_1, log(|u_1|+1), ..., cos_A, log(|u_A|+1)) into out (size 2A).
void pair_features(const Fingerprint& a, const Fingerprint& b, std::span<double> out);
std::vector<double> pair_features(const Fingerprint& a, const Fingerprint& b);

/// Row-major matrix of feature vectors.
struct FeatureMatrix {
  std::size_t dim = 0;
  std::vector<double> values;

  std::size_t rows() const { return dim == 0 ? 0 : values.size() / dim; }
  std::span<const double> row(std::size_t i) const { return {values.data() + i * dim, dim}; }
  std::span<double> row(std::size_t i) { return {values.data() + i * dim, dim}; }
};

/// Per-dimension linear map of the training range [min, max] to [-1, 1] (as libsvm's
/// svm-scale). A constant dimension maps to 0. Queries outside the range are not clipped.
class FeatureScaler {
 public:
  FeatureScaler() = default;
  /// Fits to the rows of m; throws std::invalid_argument if m has no rows.
  explicit FeatureScaler(const FeatureMatrix& m);

  void apply(std::span<double> row) const;
  void apply(FeatureMatrix& m) const;
  /// True if some entry of the unscaled row lies at its dimension's minimum (scales to -1).
  bool has_minimum(std::span<const double> row) const;

  const std::vector<double>& min() const { return min_; }
  const std::vector<double>& max() const { return max_; }

 private:
  std::vector<double> min_;
  std::vector<double> max_;
};

}  // namespace rfidslam::fingerprints
