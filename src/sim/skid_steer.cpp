// Skid-steer kinematics and wheel-tick dead reckoning.
#include "rfidslam/sim/skid_steer.hpp"

#include <cmath>
#include <stdexcept>

namespace rfidslam::sim {

namespace {

constexpr int kFl = static_cast<int>(Wheel::kFrontLeft);
constexpr int kFr = static_cast<int>(Wheel::kFrontRight);
constexpr int kRl = static_cast<int>(Wheel::kRearLeft);
constexpr int kRr = static_cast<int>(Wheel::kRearRight);

// Below this turn angle per step the arc is replaced by its second-order expansion.
constexpr double kSmallTurnRad = 1e-9;

}  // namespace

WheelSpeeds wheel_speeds(const BodyVelocity& u, double track_width_m) {
  const double left = u.v_m_s - 0.5 * u.w_rad_s * track_width_m;
  const double right = u.v_m_s + 0.5 * u.w_rad_s * track_width_m;
  WheelSpeeds w{};
  w[kFl] = left;
  w[kRl] = left;
  w[kFr] = right;
  w[kRr] = right;
  return w;
}

BodyVelocity body_velocity(const WheelSpeeds& wheels, double track_width_m) {
  const double left = 0.5 * (wheels[kFl] + wheels[kRl]);
  const double right = 0.5 * (wheels[kFr] + wheels[kRr]);
  return {0.5 * (left + right), (right - left) / track_width_m};
}

Pose2 integrate_arc(const Pose2& pose, const BodyVelocity& u, double dt_s) {
  const double d = u.v_m_s * dt_s;
  const double a = u.w_rad_s * dt_s;
  // Displacement in the start frame: d * (sin a / a, (1 - cos a) / a).
  double along = d;
  double across = 0.5 * d * a;
  if (std::abs(a) > kSmallTurnRad) {
    along = d * std::sin(a) / a;
    across = d * (1.0 - std::cos(a)) / a;
  }
  return pose * Pose2(along, across, a);
}

WheelOdometry::WheelOdometry(double ticks_per_metre, double track_width_m, const Pose2& start)
    : ticks_per_metre_(ticks_per_metre), track_width_m_(track_width_m), pose_(start) {
  if (!(ticks_per_metre > 0.0)) throw std::invalid_argument("WheelOdometry: ticks_per_metre <= 0");
  if (!(track_width_m > 0.0)) throw std::invalid_argument("WheelOdometry: track width <= 0");
}

const Pose2& WheelOdometry::update(const WheelTicks& ticks) {
  if (last_) {
    WheelSpeeds travel{};
    for (std::size_t i = 0; i < 4; ++i) {
      travel[i] = static_cast<double>(ticks.ticks[i] - last_->ticks[i]) / ticks_per_metre_;
    }
    // Travel over one "second" is the body velocity of the step with dt = 1.
    const BodyVelocity u = body_velocity(travel, track_width_m_);
    pose_ = integrate_arc(pose_, u, 1.0);
    distance_m_ += std::abs(u.v_m_s);
    turn_rad_ += std::abs(u.w_rad_s);
  }
  last_ = ticks;
  return pose_;
}

std::vector<StampedPose> integrate_wheel_ticks(const std::vector<WheelTicks>& ticks,
                                               double ticks_per_metre,
                                               double track_width_m,
                                               const Pose2& start) {
  WheelOdometry odometry(ticks_per_metre, track_width_m, start);
  std::vector<StampedPose> poses;
  poses.reserve(ticks.size());
  for (const WheelTicks& t : ticks) poses.push_back({t.t_s, odometry.update(t)});
  return poses;
}

}  // namespace rfidslam::sim
