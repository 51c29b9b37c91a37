// Mapping the UHF tags from the corrected trajectory (the paper's "another pass over the
// sensor data", Sect. VI): each detection places the tag on the antenna's boresight at
// tag_boresight_range_m; a tag's position is the count-weighted mean of its detections.
#pragma once

#include <cstddef>
#include <vector>

#include "rfidslam/core/ids.hpp"
#include "rfidslam/core/pose2.hpp"
#include "rfidslam/fingerprints/config.hpp"
#include "rfidslam/fingerprints/fingerprint.hpp"

namespace rfidslam::fingerprints {

struct TagEstimate {
  TagId tag;
  Vec2 position = Vec2::Zero();  ///< world frame [m]
  std::size_t detections = 0;    ///< (inquiry, antenna) pairs that detected it
  double reads = 0.0;            ///< summed detection counts
};

/// Tag positions from raw fingerprints and one pose per fingerprint (same order), sorted by
/// tag id. T_robot_antennas may be empty (then the robot's position is used). Throws
/// std::invalid_argument if the sizes differ or an antenna has no mounting pose.
std::vector<TagEstimate> map_tags(const std::vector<Fingerprint>& raw,
                                  const std::vector<Pose2>& T_world_robot,
                                  const std::vector<Pose2>& T_robot_antennas,
                                  const FingerprintConfig& config);

}  // namespace rfidslam::fingerprints
