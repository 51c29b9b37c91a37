// Pair features of combined fingerprints (Vorst & Zell 2010, Eq. 4-5) and their scaling.
#include "rfidslam/fingerprints/features.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace rfidslam::fingerprints {
namespace {

double squared_norm(const SparseCounts& a) {
  double s = 0.0;
  for (const TagWeight& e : a) s += e.weight * e.weight;
  return s;
}

}  // namespace

namespace {

/// Dot product and number of common tags of two sorted sparse vectors, in one merge.
struct Overlap {
  double dot = 0.0;
  std::size_t common = 0;
};

/// One pass over both vectors in tag order. Branch-free steps (session 8: the tags of two
/// fingerprints interleave unpredictably); the dot adds the common tags' products in tag order
/// and 0.0 for the others, which leaves a sum of positive terms bitwise unchanged.
Overlap overlap(const SparseCounts& a, const SparseCounts& b) {
  Overlap o;
  std::size_t i = 0;
  std::size_t j = 0;
  while (i < a.size() && j < b.size()) {
    const std::uint64_t x = a[i].tag.value;
    const std::uint64_t y = b[j].tag.value;
    const bool same = x == y;
    o.dot += same ? a[i].weight * b[j].weight : 0.0;
    o.common += same;
    i += x <= y;
    j += y <= x;
  }
  return o;
}

}  // namespace

double sparse_dot(const SparseCounts& a, const SparseCounts& b) { return overlap(a, b).dot; }

double norm(const SparseCounts& a) { return std::sqrt(squared_norm(a)); }

double cosine_similarity(const SparseCounts& a, const SparseCounts& b) {
  if (a.empty() || b.empty()) return 0.0;  // paper: cos := 0 when both are empty
  return sparse_dot(a, b) / (norm(a) * norm(b));  // Eq. (5)
}

std::size_t union_size(const SparseCounts& a, const SparseCounts& b) {
  return a.size() + b.size() - overlap(a, b).common;
}

void pair_features(const Fingerprint& a, const Fingerprint& b, std::span<double> out) {
  const std::size_t antennas = a.antennas.size();
  if (b.antennas.size() != antennas || out.size() != 2 * antennas) {
    throw std::invalid_argument("pair_features: antenna counts or output size differ");
  }
  for (std::size_t k = 0; k < antennas; ++k) {  // Eq. (4); cosine_similarity and union_size
    const SparseCounts& x = a.antennas[k];      // from one merge
    const SparseCounts& y = b.antennas[k];
    const Overlap o = overlap(x, y);
    out[2 * k] = x.empty() || y.empty() ? 0.0 : o.dot / (norm(x) * norm(y));
    out[2 * k + 1] = std::log(double(x.size() + y.size() - o.common) + 1.0);
  }
}

std::vector<double> pair_features(const Fingerprint& a, const Fingerprint& b) {
  std::vector<double> out(2 * a.antennas.size());
  pair_features(a, b, out);
  return out;
}

FeatureScaler::FeatureScaler(const FeatureMatrix& m) {
  if (m.rows() == 0) throw std::invalid_argument("FeatureScaler: no rows to fit");
  const std::span<const double> first = m.row(0);
  min_.assign(first.begin(), first.end());
  max_ = min_;
  for (std::size_t r = 1; r < m.rows(); ++r) {
    const std::span<const double> row = m.row(r);
    for (std::size_t d = 0; d < m.dim; ++d) {
      min_[d] = std::min(min_[d], row[d]);
      max_[d] = std::max(max_[d], row[d]);
    }
  }
}

void FeatureScaler::apply(std::span<double> row) const {
  if (row.size() != min_.size()) throw std::invalid_argument("FeatureScaler: dimension differs");
  for (std::size_t d = 0; d < row.size(); ++d) {
    const double range = max_[d] - min_[d];
    row[d] = range > 0.0 ? -1.0 + 2.0 * (row[d] - min_[d]) / range : 0.0;
  }
}

void FeatureScaler::apply(FeatureMatrix& m) const {
  for (std::size_t r = 0; r < m.rows(); ++r) apply(m.row(r));
}

bool FeatureScaler::has_minimum(std::span<const double> row) const {
  for (std::size_t d = 0; d < row.size(); ++d) {
    if (max_[d] > min_[d] && row[d] <= min_[d]) return true;
  }
  return false;
}

}  // namespace rfidslam::fingerprints
