// Kinematics of a 4-wheel skid-steer robot: wheel surface speeds from body velocity and back,
// exact constant-velocity (arc) motion, and dead reckoning from cumulative wheel encoder ticks.
//
// Skid-steer robots turn by driving the left and right wheel pairs at different speeds; the
// wheels skid sideways while turning, so the track width that relates wheel speeds to the turn
// rate is an *effective* one (larger than the geometric one). Everything here uses that
// effective track, as a calibrated real robot's odometry does.
#pragma once

#include <array>
#include <optional>

#include "rfidslam/core/pose2.hpp"
#include "rfidslam/core/run_data.hpp"

namespace rfidslam::sim {

/// Forward speed and turn rate of the robot body.
struct BodyVelocity {
  double v_m_s = 0.0;
  double w_rad_s = 0.0;
};

/// Surface speeds of the four wheels [m/s], indexed by Wheel.
using WheelSpeeds = std::array<double, 4>;

/// Wheel speeds that realise body velocity u: left = v - w B/2, right = v + w B/2.
WheelSpeeds wheel_speeds(const BodyVelocity& u, double track_width_m);

/// Body velocity implied by wheel speeds (mean of each side, then the inverse of wheel_speeds).
BodyVelocity body_velocity(const WheelSpeeds& wheels, double track_width_m);

/// Pose after moving with constant body velocity u for dt_s (exact arc; straight line when
/// the turn rate is small).
Pose2 integrate_arc(const Pose2& pose, const BodyVelocity& u, double dt_s);

/// Dead reckoning from cumulative wheel ticks, as the robot's own odometry computes it.
class WheelOdometry {
 public:
  /// Throws std::invalid_argument for a non-positive ticks_per_metre or track width.
  WheelOdometry(double ticks_per_metre, double track_width_m, const Pose2& start = {});

  /// Advances by the ticks since the previous call (the first call only sets the reference).
  const Pose2& update(const WheelTicks& ticks);
  const Pose2& pose() const { return pose_; }
  /// Distance [m] and absolute turn [rad] accumulated so far.
  double distance_m() const { return distance_m_; }
  double turn_rad() const { return turn_rad_; }

 private:
  double ticks_per_metre_;
  double track_width_m_;
  Pose2 pose_;
  std::optional<WheelTicks> last_;
  double distance_m_ = 0.0;
  double turn_rad_ = 0.0;
};

/// Dead-reckoned poses for a whole tick stream (one pose per record, the first at `start`).
std::vector<StampedPose> integrate_wheel_ticks(const std::vector<WheelTicks>& ticks,
                                               double ticks_per_metre,
                                               double track_width_m,
                                               const Pose2& start = {});

}  // namespace rfidslam::sim
