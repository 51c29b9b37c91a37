// Hand-made fingerprints and runs for the fingerprints tests.
#pragma once

#include <initializer_list>
#include <utility>
#include <vector>

#include "rfidslam/fingerprints/fingerprint.hpp"

namespace rfidslam::fingerprints::testing {

/// A sparse vector from (tag, weight) pairs, in the given (sorted) order.
inline SparseCounts counts(std::initializer_list<std::pair<std::uint64_t, double>> entries) {
  SparseCounts out;
  for (const auto& [tag, w] : entries) out.push_back({TagId{tag}, w});
  return out;
}

/// A fingerprint with given travel, rotation, pose and per-antenna vectors.
inline Fingerprint fingerprint(double travel_m, double rotation_rad,
                               std::vector<SparseCounts> antennas, Pose2 pose = {}) {
  Fingerprint f;
  f.odometry.travel_m = travel_m;
  f.odometry.rotation_rad = rotation_rad;
  f.odometry.pose = pose;
  f.antennas = std::move(antennas);
  return f;
}

}  // namespace rfidslam::fingerprints::testing
