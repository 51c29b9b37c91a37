// Self-supervised training data (Vorst & Zell 2010, Sect. IV-B.1-2): pairs of combined
// fingerprints less than 10 m apart in travelled distance, labelled by their odometric pose
// difference (Eq. 6), scaled to [-1, 1], with LC+ outliers removed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "rfidslam/core/pose2.hpp"
#include "rfidslam/fingerprints/config.hpp"
#include "rfidslam/fingerprints/features.hpp"
#include "rfidslam/fingerprints/fingerprint.hpp"

namespace rfidslam::fingerprints {

/// Eq. (6): LC+ if |delta d| < label_max_distance_m and |delta theta| <= label_max_rotation_rad.
bool is_positive_pair(const Pose2& a, const Pose2& b, const FingerprintConfig& config);

/// The labelled, scaled training data and what the covariance table needs.
struct TrainingSet {
  FeatureMatrix features;              ///< scaled rows
  std::vector<std::uint8_t> positive;  ///< 1 = LC+, 0 = LC-
  std::vector<Pose2> relative;         ///< odometric pose of j in the frame of i
  std::vector<std::size_t> first;      ///< fingerprint index i of each row
  std::vector<std::size_t> second;     ///< fingerprint index j of each row (j > i)
  FeatureScaler scaler;                ///< fitted to all pairs before outlier removal
  std::size_t pairs_considered = 0;    ///< pairs within the travel window
  std::size_t outliers_removed = 0;    ///< LC+ rows dropped
  std::size_t positives() const;
  std::size_t size() const { return positive.size(); }
};

/// Unordered pairs (i, j), i < j, with d_j - d_i < training_max_travel_m: all of them, or a
/// seeded Bernoulli sample of about max_training_samples when that is non-zero.
std::vector<std::pair<std::size_t, std::size_t>> training_pairs(
    const std::vector<Fingerprint>& combined, const FingerprintConfig& config);

/// Appends the unscaled row of pair (i, j), i < j, with its label and relative pose.
void append_pair(TrainingSet& unscaled, const std::vector<Fingerprint>& combined, std::size_t i,
                 std::size_t j, const FingerprintConfig& config);

/// Fits the scaler to unscaled rows, removes LC+ outliers (if configured) and scales.
TrainingSet scale_and_filter(TrainingSet unscaled, const FingerprintConfig& config);

/// Builds the training set from combined fingerprints: features, labels, scaling, outliers.
/// An empty set (fewer than two fingerprints) is returned as such.
TrainingSet make_training_set(const std::vector<Fingerprint>& combined,
                              const FingerprintConfig& config);

}  // namespace rfidslam::fingerprints
