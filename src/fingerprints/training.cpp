// Self-supervised training data (Vorst & Zell 2010, Sect. IV-B.1-2, Eq. 6).
#include "rfidslam/fingerprints/training.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <tbb/parallel_for.h>

#include "rfidslam/core/random.hpp"

namespace rfidslam::fingerprints {
namespace {

/// Number of pairs (i, j), i < j, within the travel window (two pointers).
std::size_t count_pairs(const std::vector<Fingerprint>& f, double window_m) {
  std::size_t total = 0;
  std::size_t end = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    end = std::max(end, i + 1);
    while (end < f.size() && f[end].odometry.travel_m - f[i].odometry.travel_m < window_m) ++end;
    total += end - i - 1;
  }
  return total;
}

/// Raw (unscaled) features of the given pairs, computed in parallel by row.
FeatureMatrix raw_features(const std::vector<Fingerprint>& combined,
                           const std::vector<std::pair<std::size_t, std::size_t>>& pairs) {
  FeatureMatrix m;
  m.dim = 2 * combined.front().antennas.size();
  m.values.resize(pairs.size() * m.dim);
  tbb::parallel_for(std::size_t{0}, pairs.size(), [&](std::size_t r) {
    pair_features(combined[pairs[r].first], combined[pairs[r].second], m.row(r));
  });
  return m;
}

/// Keeps the rows with keep[r] != 0, in order.
void keep_rows(TrainingSet& set, const std::vector<std::uint8_t>& keep) {
  std::size_t out = 0;
  const std::size_t dim = set.features.dim;
  for (std::size_t r = 0; r < set.size(); ++r) {
    if (!keep[r]) continue;
    std::copy_n(set.features.values.begin() + std::ptrdiff_t(r * dim), dim,
                set.features.values.begin() + std::ptrdiff_t(out * dim));
    set.positive[out] = set.positive[r];
    set.relative[out] = set.relative[r];
    set.first[out] = set.first[r];
    set.second[out] = set.second[r];
    ++out;
  }
  set.features.values.resize(out * dim);
  set.positive.resize(out);
  set.relative.resize(out);
  set.first.resize(out);
  set.second.resize(out);
}

}  // namespace

bool is_positive_pair(const Pose2& a, const Pose2& b, const FingerprintConfig& config) {
  const double dd = (a.translation() - b.translation()).norm();
  const double dtheta = std::abs(wrap_angle(a.yaw() - b.yaw()));
  return dd < config.label_max_distance_m && dtheta <= config.label_max_rotation_rad;  // Eq. (6)
}

std::size_t TrainingSet::positives() const {
  return static_cast<std::size_t>(std::count(positive.begin(), positive.end(), 1));
}

std::vector<std::pair<std::size_t, std::size_t>> training_pairs(
    const std::vector<Fingerprint>& combined, const FingerprintConfig& config) {
  const double window = config.training_max_travel_m;
  const std::size_t total = count_pairs(combined, window);
  double keep_p = 1.0;
  if (config.max_training_samples > 0 && total > config.max_training_samples) {
    keep_p = double(config.max_training_samples) / double(total);
  }
  Rng rng = make_rng(config.seed, "fingerprints.training");
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  pairs.reserve(std::size_t(double(total) * keep_p * 1.05) + 16);
  for (std::size_t i = 0; i < combined.size(); ++i) {
    for (std::size_t j = i + 1; j < combined.size(); ++j) {
      if (combined[j].odometry.travel_m - combined[i].odometry.travel_m >= window) break;
      if (keep_p < 1.0 && u(rng) >= keep_p) continue;
      pairs.emplace_back(i, j);
    }
  }
  return pairs;
}

void append_pair(TrainingSet& unscaled, const std::vector<Fingerprint>& combined, std::size_t i,
                 std::size_t j, const FingerprintConfig& config) {
  FeatureMatrix& m = unscaled.features;
  m.dim = 2 * combined[i].antennas.size();
  m.values.resize(m.values.size() + m.dim);
  pair_features(combined[i], combined[j], m.row(m.rows() - 1));
  const Pose2& a = combined[i].odometry.pose;
  const Pose2& b = combined[j].odometry.pose;
  unscaled.positive.push_back(is_positive_pair(a, b, config) ? 1 : 0);
  unscaled.relative.push_back(a.between(b));
  unscaled.first.push_back(i);
  unscaled.second.push_back(j);
  ++unscaled.pairs_considered;
}

TrainingSet scale_and_filter(TrainingSet set, const FingerprintConfig& config) {
  if (set.size() == 0) return set;
  set.scaler = FeatureScaler(set.features);
  set.outliers_removed = 0;
  if (config.remove_positive_outliers) {  // Sect. IV-B.2: LC+ rows with an entry at -1
    std::vector<std::uint8_t> keep(set.size(), 1);
    for (std::size_t r = 0; r < set.size(); ++r) {
      if (set.positive[r] && set.scaler.has_minimum(set.features.row(r))) {
        keep[r] = 0;
        ++set.outliers_removed;
      }
    }
    keep_rows(set, keep);
  }
  set.scaler.apply(set.features);
  return set;
}

TrainingSet make_training_set(const std::vector<Fingerprint>& combined,
                              const FingerprintConfig& config) {
  TrainingSet set;
  if (combined.size() < 2) return set;
  const auto pairs = training_pairs(combined, config);
  set.pairs_considered = pairs.size();
  if (pairs.empty()) return set;
  set.features = raw_features(combined, pairs);
  for (const auto& [i, j] : pairs) {
    const Pose2& a = combined[i].odometry.pose;
    const Pose2& b = combined[j].odometry.pose;
    set.positive.push_back(is_positive_pair(a, b, config) ? 1 : 0);
    set.relative.push_back(a.between(b));
    set.first.push_back(i);
    set.second.push_back(j);
  }
  return scale_and_filter(std::move(set), config);
}

}  // namespace rfidslam::fingerprints
