// A fast synthetic source of UHF inquiries for tests and scale benchmarks (not the simulator):
// a warehouse of parallel aisles between tagged shelves, a seeded random route along them,
// a cardioid detection lobe per antenna with a per-tag, per-place fading offset that is stable
// over time, Gen2-like counts, and odometry with scale and heading drift.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "rfidslam/core/pose2.hpp"
#include "rfidslam/core/run_data.hpp"

namespace rfidslam::fingerprints {

struct SyntheticConfig {
  std::uint64_t seed = 1;
  int aisles = 3;                   ///< parallel aisles along x
  double aisle_length_m = 12.0;     ///< [m]
  double aisle_spacing_m = 3.0;     ///< centre to centre [m]; shelves lie in between
  std::size_t tags = 400;           ///< on the shelves and outer walls
  std::size_t inquiries = 1000;     ///< length of the run
  double inquiry_spacing_m = 0.25;  ///< travel between inquiries [m]
  double speed_m_s = 0.5;           ///< for the time stamps
  double lateral_jitter_m = 0.4;    ///< random offset of each pass from the aisle's centre [m]
  std::vector<Pose2> T_robot_antennas = {Pose2(0, 0, 0.785398), Pose2(0, 0, 2.356194),
                                         Pose2(0, 0, -0.785398), Pose2(0, 0, -2.356194)};
  double range_m = 2.5;             ///< main-lobe range on boresight [m]
  double cardioid_a = 0.37;         ///< r(theta) = range (a + (1 - a) cos theta)
  double p_max = 0.95;              ///< detection probability well inside the lobe
  double edge_m = 0.3;              ///< softness of the lobe's edge [m]
  double fading_sigma = 0.25;       ///< log-normal range factor per tag, antenna, place [-]
  double fading_cell_m = 0.5;       ///< size of a "place" of the fading field [m]
  int rounds = 5;                   ///< inventory rounds per inquiry
  double odometry_scale_error = 0.02;     ///< systematic share of distance [-]
  double odometry_yaw_drift_rad_per_m = 0.004;  ///< systematic heading drift [rad/m]
  double odometry_yaw_noise_rad_sqrt_m = 0.01;  ///< random heading walk [rad/sqrt(m)]
};

/// One run: uhf_inquiries, odometry, truth, tag_truth and the antennas in the description.
Run synthetic_uhf_run(const SyntheticConfig& config);

}  // namespace rfidslam::fingerprints
