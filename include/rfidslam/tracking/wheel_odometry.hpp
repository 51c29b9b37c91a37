// Four-wheel odometry of a skid-steer robot: per-interval travelled distance d and encoder
// turn alpha from the cumulative tick counts (Kleiner's input u = (d, alpha)), and the slip
// features, the four pairwise wheel-velocity differences (left, right, front, rear).
#pragma once

#include <array>
#include <vector>

#include "rfidslam/core/run_data.hpp"

namespace rfidslam::tracking {

/// The motion the encoders report between two tick records.
struct OdometryStep {
  double t0_s = 0.0;
  double t1_s = 0.0;
  std::array<double, 4> wheel_distance_m{};  ///< per wheel, indexed by Wheel
  double d_m = 0.0;        ///< travelled distance: mean of the four wheels
  double alpha_rad = 0.0;  ///< turn: (right - left) / (track width * track_width_scale)
};

/// One step per pair of consecutive tick records. track_width_scale > 1 models the wider
/// effective track of skid steering. Throws std::invalid_argument if times are not finite or
/// go backwards (naming the record index), or the robot has no ticks_per_metre/track width.
std::vector<OdometryStep> wheel_odometry_steps(const std::vector<WheelTicks>& ticks,
                                               const RobotDescription& robot,
                                               double track_width_scale = 1.0);

/// The slip features: wheel-velocity differences [m/s]
/// (v_FL - v_RL, v_FR - v_RR, v_FL - v_FR, v_RL - v_RR) = (left, right, front, rear).
using SlipFeatures = std::array<double, 4>;
inline constexpr int kSlipFeatureCount = 4;

/// Slip features at the end of every step of wheel_odometry_steps(ticks): wheel velocities are
/// averaged over the last window_s seconds (at least one record interval), which smooths the
/// tick quantisation. Result has ticks.size() - 1 entries (empty for fewer than 2 records).
std::vector<SlipFeatures> slip_features(const std::vector<WheelTicks>& ticks,
                                        const RobotDescription& robot, double window_s);

/// Slip features from four wheel velocities [m/s], indexed by Wheel.
SlipFeatures slip_features_from_velocities(const std::array<double, 4>& v);

}  // namespace rfidslam::tracking
