// Four-wheel odometry of a skid-steer robot: per-interval travelled distance d and encoder
// turn alpha from the cumulative tick counts (Kleiner's input u = (d, alpha)), and the slip
// features, the four pairwise wheel-velocity differences (left, right, front, rear) and,
// with an IMU, the side-speed difference its turn does not explain.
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

/// The slip features [m/s]: the wheel-velocity differences
/// (v_FL - v_RL, v_FR - v_RR, v_FL - v_FR, v_RL - v_RR) = (left, right, front, rear), then two
/// from the IMU over the same window: the side-speed difference the IMU's turn does not
/// explain, (v_R - v_L) - B w_imu (the sides' mean wheel speeds, B the nominal track width),
/// and the turning speed B |w_imu| it is to be read against. On slip the wheels' turn and the
/// body's differ (each side's wheels spin and lose contact by their own share), so the
/// residual sees a slip the four wheels' differences alone may hide in encoder noise. Without
/// an IMU the IMU features are 0. Features 0-5 are over the feature window, 6-11 the same over
/// kLongSlipWindows windows (less encoder noise, the slip episode's mean).
using SlipFeatures = std::array<double, 12>;
inline constexpr int kSlipFeatureCount = 12;
/// The first kWheelSlipFeatureCount features are the encoders' alone over the short window
/// (version 1 slip models use only these).
inline constexpr int kWheelSlipFeatureCount = 4;
inline constexpr int kSlipFeaturesPerWindow = 6;
inline constexpr double kLongSlipWindows = 3.0;

/// Whether feature i comes from the IMU.
constexpr bool is_imu_slip_feature(int i) { return i % kSlipFeaturesPerWindow >= kWheelSlipFeatureCount; }

/// Slip features at the end of every step of wheel_odometry_steps(ticks): wheel velocities are
/// averaged over the last window_s seconds (at least one record interval), which smooths the
/// tick quantisation. Result has ticks.size() - 1 entries (empty for fewer than 2 records).
/// The IMU features are 0.
std::vector<SlipFeatures> slip_features(const std::vector<WheelTicks>& ticks,
                                        const RobotDescription& robot, double window_s);

/// The same with the IMU features, the IMU's yaw change taken over the same window (yaw
/// interpolated at the tick times along the shorter arc, clamped to the IMU's time span).
/// Fewer than 2 IMU readings: as without the IMU. Throws std::invalid_argument as
/// slip_features, and if IMU times are not finite or go backwards.
std::vector<SlipFeatures> slip_features(const std::vector<WheelTicks>& ticks,
                                        const std::vector<ImuReading>& imu,
                                        const RobotDescription& robot, double window_s);

/// The short window's wheel features from four wheel velocities [m/s], indexed by Wheel (all
/// others 0).
SlipFeatures slip_features_from_velocities(const std::array<double, 4>& v);

/// The two IMU features from the sides' mean wheel speeds [m/s] and the IMU's turn rate.
void set_imu_slip_features(SlipFeatures& f, double v_left_m_s, double v_right_m_s,
                           double imu_turn_rate_rad_s, double track_width_m);

}  // namespace rfidslam::tracking
