#include "rfidslam/tracking/wheel_odometry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "imu_yaw.hpp"

namespace rfidslam::tracking {
namespace {

constexpr auto kFL = static_cast<std::size_t>(Wheel::kFrontLeft);
constexpr auto kFR = static_cast<std::size_t>(Wheel::kFrontRight);
constexpr auto kRL = static_cast<std::size_t>(Wheel::kRearLeft);
constexpr auto kRR = static_cast<std::size_t>(Wheel::kRearRight);

void check_robot(const RobotDescription& robot) {
  if (!(robot.ticks_per_metre > 0.0) || !std::isfinite(robot.ticks_per_metre)) {
    throw std::invalid_argument("wheel odometry: robot ticks_per_metre must be positive");
  }
  if (!(robot.track_width_m > 0.0) || !std::isfinite(robot.track_width_m)) {
    throw std::invalid_argument("wheel odometry: robot track_width_m must be positive");
  }
}

void check_times(const std::vector<WheelTicks>& ticks) {
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    if (!std::isfinite(ticks[i].t_s)) {
      throw std::invalid_argument("wheel ticks: record " + std::to_string(i) + ": time not finite");
    }
    if (i > 0 && ticks[i].t_s < ticks[i - 1].t_s) {
      throw std::invalid_argument("wheel ticks: record " + std::to_string(i) +
                                  ": time goes backwards (" + std::to_string(ticks[i].t_s) +
                                  " s after " + std::to_string(ticks[i - 1].t_s) + " s)");
    }
  }
}

void check_imu_times(const std::vector<ImuReading>& imu) {
  for (std::size_t i = 0; i < imu.size(); ++i) {
    if (!std::isfinite(imu[i].t_s) || !std::isfinite(imu[i].yaw_rad)) {
      throw std::invalid_argument("imu: record " + std::to_string(i) + ": time or yaw not finite");
    }
    if (i > 0 && imu[i].t_s < imu[i - 1].t_s) {
      throw std::invalid_argument("imu: record " + std::to_string(i) + ": time goes backwards (" +
                                  std::to_string(imu[i].t_s) + " s after " +
                                  std::to_string(imu[i - 1].t_s) + " s)");
    }
  }
}

std::array<double, 4> wheel_travel(const WheelTicks& a, const WheelTicks& b, double ticks_per_m) {
  std::array<double, 4> d{};
  for (std::size_t w = 0; w < 4; ++w) {
    d[w] = static_cast<double>(b.ticks[w] - a.ticks[w]) / ticks_per_m;
  }
  return d;
}

}  // namespace

std::vector<OdometryStep> wheel_odometry_steps(const std::vector<WheelTicks>& ticks,
                                               const RobotDescription& robot,
                                               double track_width_scale) {
  check_robot(robot);
  check_times(ticks);
  if (!(track_width_scale > 0.0)) {
    throw std::invalid_argument("wheel odometry: track_width_scale must be positive");
  }
  const double track = robot.track_width_m * track_width_scale;
  std::vector<OdometryStep> steps;
  steps.reserve(ticks.size());
  for (std::size_t i = 1; i < ticks.size(); ++i) {
    OdometryStep s{.t0_s = ticks[i - 1].t_s, .t1_s = ticks[i].t_s};
    s.wheel_distance_m = wheel_travel(ticks[i - 1], ticks[i], robot.ticks_per_metre);
    const auto& w = s.wheel_distance_m;
    const double left = 0.5 * (w[kFL] + w[kRL]);
    const double right = 0.5 * (w[kFR] + w[kRR]);
    s.d_m = 0.5 * (left + right);
    s.alpha_rad = (right - left) / track;
    steps.push_back(s);
  }
  return steps;
}

SlipFeatures slip_features_from_velocities(const std::array<double, 4>& v) {
  return {v[kFL] - v[kRL], v[kFR] - v[kRR], v[kFL] - v[kFR], v[kRL] - v[kRR]};
}

void set_imu_slip_features(SlipFeatures& f, double v_left_m_s, double v_right_m_s,
                           double imu_turn_rate_rad_s, double track_width_m) {
  f[4] = (v_right_m_s - v_left_m_s) - track_width_m * imu_turn_rate_rad_s;
  f[5] = track_width_m * std::abs(imu_turn_rate_rad_s);
}

std::vector<SlipFeatures> slip_features(const std::vector<WheelTicks>& ticks,
                                        const RobotDescription& robot, double window_s) {
  return slip_features(ticks, {}, robot, window_s);
}

std::vector<SlipFeatures> slip_features(const std::vector<WheelTicks>& ticks,
                                        const std::vector<ImuReading>& imu,
                                        const RobotDescription& robot, double window_s) {
  check_robot(robot);
  check_times(ticks);
  check_imu_times(imu);
  std::vector<SlipFeatures> out;
  if (ticks.size() < 2) return out;
  out.reserve(ticks.size() - 1);
  detail::ImuYaw yaw_end(imu);  // one per end of a window: each moves forward only
  // The short window (window_s) and the long one (kLongSlipWindows times it).
  std::array<std::size_t, 2> start{};  // latest record at least the window before the current one
  std::array<detail::ImuYaw, 2> yaw_start{detail::ImuYaw(imu), detail::ImuYaw(imu)};
  const std::array<double, 2> window{window_s, kLongSlipWindows * window_s};
  for (std::size_t i = 1; i < ticks.size(); ++i) {
    SlipFeatures f{};
    for (std::size_t k = 0; k < 2; ++k) {
      std::size_t& s = start[k];
      while (s + 1 < i && ticks[i].t_s - ticks[s + 1].t_s >= window[k]) ++s;
      const double dt = ticks[i].t_s - ticks[s].t_s;
      std::array<double, 4> v{};
      if (dt > 0.0) {
        const std::array<double, 4> d = wheel_travel(ticks[s], ticks[i], robot.ticks_per_metre);
        for (std::size_t w = 0; w < 4; ++w) v[w] = d[w] / dt;
      }
      SlipFeatures g = slip_features_from_velocities(v);
      if (imu.size() >= 2 && dt > 0.0) {
        const double turn = wrap_angle(yaw_end.at(ticks[i].t_s) - yaw_start[k].at(ticks[s].t_s));
        set_imu_slip_features(g, 0.5 * (v[kFL] + v[kRL]), 0.5 * (v[kFR] + v[kRR]), turn / dt,
                              robot.track_width_m);
      }
      std::copy_n(g.begin(), kSlipFeaturesPerWindow, f.begin() + k * kSlipFeaturesPerWindow);
    }
    out.push_back(f);
  }
  return out;
}

}  // namespace rfidslam::tracking
