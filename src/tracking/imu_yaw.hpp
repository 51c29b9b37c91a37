// Internal to tracking: the IMU's yaw at any time of a run.
#pragma once

#include <vector>

#include "rfidslam/core/run_data.hpp"

namespace rfidslam::tracking::detail {

/// Yaw of the IMU at t, interpolated along the shorter arc; clamped at the ends. Lookups are
/// fastest at non-decreasing times (the hint moves from the last one). Needs >= 2 readings.
class ImuYaw {
 public:
  explicit ImuYaw(const std::vector<ImuReading>& imu) : imu_(imu) {}
  double at(double t) {
    if (t <= imu_.front().t_s) return imu_.front().yaw_rad;
    if (t >= imu_.back().t_s) return imu_.back().yaw_rad;
    while (hint_ > 0 && imu_[hint_].t_s > t) --hint_;
    while (hint_ + 1 < imu_.size() && imu_[hint_ + 1].t_s <= t) ++hint_;
    const ImuReading& a = imu_[hint_];
    const ImuReading& b = imu_[hint_ + 1];
    const double f = b.t_s > a.t_s ? (t - a.t_s) / (b.t_s - a.t_s) : 0.0;
    return a.yaw_rad + f * wrap_angle(b.yaw_rad - a.yaw_rad);
  }

 private:
  const std::vector<ImuReading>& imu_;
  std::size_t hint_ = 0;
};

}  // namespace rfidslam::tracking::detail
