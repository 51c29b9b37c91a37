// One simulated robot inside a Simulation (internal): its waypoint follower, drive with slip
// and collisions, encoder errors, sensors and the Run it records.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "rfidslam/core/random.hpp"
#include "rfidslam/core/run_data.hpp"
#include "rfidslam/sim/robot_config.hpp"
#include "rfidslam/sim/sensors.hpp"
#include "rfidslam/sim/skid_steer.hpp"
#include "rfidslam/sim/tag_index.hpp"

namespace rfidslam::sim {

/// The world as the robots share it: materials, clearance, HF tags (including dropped ones).
struct SharedWorld {
  world::World world;
  GridMap<float> clearance_m;  ///< distance to the nearest non-free cell
  TagIndex hf_index;           ///< over world.hf_tags, same order
  std::uint64_t next_tag_id = 1;
  std::uint64_t fading_seed = 0;
};

/// Periodic trigger: fires at the first step at or after 0, T, 2T, ... (T = 1 / rate), so the
/// mean rate is exact even when T is not a multiple of the step.
class StepTimer {
 public:
  explicit StepTimer(double rate_hz) : period_s_(1.0 / rate_hz) {}
  bool fires(double t_s) {
    if (t_s + 1e-9 < next_s_) return false;
    ++count_;
    next_s_ = static_cast<double>(count_) * period_s_;
    return true;
  }

 private:
  double period_s_;
  double next_s_ = 0.0;
  std::int64_t count_ = 0;
};

class RobotSim {
 public:
  RobotSim(const RobotConfig& config,
           RobotId id,
           const Pose2& start,
           std::int64_t start_step,
           double step_s,
           SharedWorld& shared,
           std::uint64_t seed);

  /// Records the sensors due at global step `step`, then moves by one step.
  void step(std::int64_t step, SharedWorld& shared);
  void set_path(std::vector<Vec2> waypoints);
  bool started(std::int64_t step) const { return step >= start_step_; }
  bool idle() const { return next_waypoint_ >= path_.size(); }
  const Run& run() const { return run_; }
  Run& run() { return run_; }
  const Pose2& pose() const { return pose_; }
  bool slipping() const { return slipping_; }
  bool stuck() const { return stuck_; }
  double distance_m() const { return distance_m_; }
  int tags_left() const { return tags_left_; }

 private:
  BodyVelocity command(const SharedWorld& shared);
  bool line_clear(const Vec2& from, const Vec2& to, const SharedWorld& shared) const;
  BodyVelocity back_off(const SharedWorld& shared) const;
  BodyVelocity limit(const BodyVelocity& wanted) const;
  void update_slip(const SharedWorld& shared);
  void update_traction();
  WheelSpeeds drive_wheels(const BodyVelocity& u, BodyVelocity& body) const;
  void move(const BodyVelocity& u, const SharedWorld& shared);
  void count_wheels(const WheelSpeeds& wheels);
  void record(double t_s, SharedWorld& shared);
  void read_hf(double t_s, SharedWorld& shared);
  void maybe_drop(double t_s, SharedWorld& shared);
  bool collides(const Vec2& p, const SharedWorld& shared) const;

  RobotConfig config_;
  std::int64_t start_step_;
  double step_s_;
  Rng motion_rng_, encoder_rng_, imu_rng_, laser_rng_, hf_rng_, uhf_rng_, traction_rng_;
  StepTimer encoder_timer_, imu_timer_, laser_timer_, hf_timer_, uhf_timer_;
  // Motion state.
  Pose2 pose_;
  double unwrapped_yaw_ = 0.0;
  BodyVelocity velocity_;        ///< commanded, after limits
  double true_turn_rate_ = 0.0;  ///< of the body, last step
  std::vector<Vec2> path_;
  std::size_t next_waypoint_ = 0;
  bool slipping_ = false;
  double slip_loss_ = 0.0;
  bool stuck_ = false;
  // Traction: per-wheel unit Ornstein-Uhlenbeck processes, grips of a stuck episode, and the
  // wheels' surface speeds of the last step.
  std::array<double, 4> wheel_variation_{};
  std::array<double, 4> stuck_grip_{};
  WheelSpeeds wheel_speed_{};
  double stuck_s_ = 0.0;
  double recovery_left_s_ = 0.0;
  double recovery_extra_s_ = 0.0;  ///< recovery time left beyond recovery_s, to reach clearance
  int recoveries_here_ = 0;
  double distance_m_ = 0.0;
  // Encoders: systematic errors and cumulative measured travel per wheel.
  std::array<double, 4> wheel_scale_{};
  double track_true_m_ = 0.0;
  std::array<double, 4> wheel_travel_m_{};
  WheelOdometry odometry_;
  // Sensors.
  std::optional<ImuModel> imu_;
  std::optional<UhfReader> uhf_;
  std::optional<LaserScan> last_scan_;
  int tags_left_ = 0;
  double since_drop_check_m_ = 0.0;
  std::vector<Vec2> known_tags_;  ///< dropped or read by this robot
  std::vector<std::uint64_t> known_ids_;
  std::vector<std::uint32_t> nearby_;
  Run run_;
};

}  // namespace rfidslam::sim
