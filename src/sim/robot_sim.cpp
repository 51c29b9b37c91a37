// One simulated robot: follower, drive, encoders and sensors.
#include "robot_sim.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace rfidslam::sim {

namespace {

constexpr double kRecoverySpeedShare = 0.3;      // of max speed, during a recovery
constexpr double kRecoveryAlignRad = 0.5;        // move only when this well aligned
constexpr int kRecoveriesBeforeSkip = 3;         // then skip the blocked part of the path
constexpr double kSkipDistanceM = 1.0;           // skip waypoints closer than this
constexpr double kFinalApproachGain = 0.8;       // [1/s]: slow down near the final waypoint
constexpr double kFinalApproachMinSpeed = 0.05;  // [m/s]
constexpr double kMaxWheelSlip = 0.98;           // a wheel's slip ratio stays below this
constexpr double kSightMarginM = 0.03;           // a pursuit point needs this much room [m]
constexpr double kSightStepM = 0.05;             // steps of the line-of-sight check [m]
constexpr int kSightBacktrack = 8;               // waypoints tried before the pursuit point
constexpr double kRecoveryClearanceM = 0.10;     // recovery goes on until this much room [m]
constexpr double kRecoveryExtraShare = 1.0;      // ... for at most this share of recovery_s

bool is_right(std::size_t wheel) {
  return wheel == static_cast<std::size_t>(Wheel::kFrontRight) ||
         wheel == static_cast<std::size_t>(Wheel::kRearRight);
}

double step_toward(double from, double to, double max_change) {
  return from + std::clamp(to - from, -max_change, max_change);
}

}  // namespace

RobotSim::RobotSim(const RobotConfig& config,
                   RobotId id,
                   const Pose2& start,
                   std::int64_t start_step,
                   double step_s,
                   SharedWorld& shared,
                   std::uint64_t seed)
    : config_(config),
      start_step_(start_step),
      step_s_(step_s),
      motion_rng_(make_rng(seed, "motion")),
      encoder_rng_(make_rng(seed, "encoders")),
      imu_rng_(make_rng(seed, "imu")),
      laser_rng_(make_rng(seed, "laser")),
      hf_rng_(make_rng(seed, "hf")),
      uhf_rng_(make_rng(seed, "uhf")),
      traction_rng_(make_rng(seed, "traction")),
      encoder_timer_(config.encoders.rate_hz),
      imu_timer_(config.imu.rate_hz),
      laser_timer_(config.laser.rate_hz),
      hf_timer_(config.hf.rate_hz),
      uhf_timer_(config.uhf.rate_hz),
      pose_(start),
      unwrapped_yaw_(start.yaw()),
      odometry_(config.encoders.ticks_per_metre, config.drive.track_width_m, start),
      tags_left_(config.dropper.enabled ? config.dropper.magazine : 0) {
  const OdometryNoise& noise = config.encoders.noise;
  std::normal_distribution<double> unit(0.0, 1.0);
  for (double& s : wheel_scale_) s = noise.scale_sigma * unit(encoder_rng_);
  track_true_m_ = config.drive.track_width_m * (1.0 + noise.track_sigma * unit(encoder_rng_));
  std::normal_distribution<double> unit_traction(0.0, 1.0);
  for (double& z : wheel_variation_) z = unit_traction(traction_rng_);
  if (config.imu.enabled) imu_.emplace(config.imu, imu_rng_);
  if (config.uhf.enabled) uhf_.emplace(config.uhf, shared.world, shared.fading_seed);
  run_.info.robot = id;
  run_.info.robot_description = config.description();
}

void RobotSim::set_path(std::vector<Vec2> waypoints) {
  path_ = std::move(waypoints);
  next_waypoint_ = 0;
  recoveries_here_ = 0;
}

bool RobotSim::line_clear(const Vec2& from, const Vec2& to, const SharedWorld& shared) const {
  const GridMap<float>& clearance = shared.clearance_m;
  // The margin, or as much room as the robot has now (it may already stand closer).
  const double here = clearance.get(clearance.limits().cell_of(from)).value_or(0.0f);
  const double need = std::min(
      here, config_.drive.radius_m + kSightMarginM + 0.5 * clearance.limits().resolution_m());
  const double length = (to - from).norm();
  const int steps = static_cast<int>(std::ceil(length / kSightStepM));
  for (int i = 1; i <= steps; ++i) {
    const Vec2 q = from + (to - from) * (static_cast<double>(i) / steps);
    const std::optional<float> c = clearance.get(clearance.limits().cell_of(q));
    if (!c || *c < need) return false;
  }
  return true;
}

BodyVelocity RobotSim::command(const SharedWorld& shared) {
  const ControllerConfig& c = config_.controller;
  const DriveConfig& d = config_.drive;
  const Vec2 p = pose_.translation();
  const std::size_t before = next_waypoint_;
  while (next_waypoint_ + 1 < path_.size() && (path_[next_waypoint_] - p).norm() < c.lookahead_m) {
    ++next_waypoint_;
  }
  if (next_waypoint_ + 1 == path_.size() && (path_.back() - p).norm() < c.goal_tolerance_m) {
    next_waypoint_ = path_.size();
  }
  if (next_waypoint_ != before) recoveries_here_ = 0;
  if (idle()) return {};
  // Pure pursuit with line of sight (as a local planner would check): if the footprint cannot
  // sweep straight to the pursuit point (the robot is off the path next to a door jamb or a
  // corner), aim at the latest earlier waypoint it can reach, back towards the path.
  // Never back past the path point nearest to the robot (it would turn back).
  const std::size_t first =
      next_waypoint_ > static_cast<std::size_t>(kSightBacktrack) ? next_waypoint_ - kSightBacktrack
                                                                  : 0;
  std::size_t nearest = next_waypoint_;
  for (std::size_t i = first; i < next_waypoint_; ++i) {
    if ((path_[i] - p).norm() < (path_[nearest] - p).norm()) nearest = i;
  }
  std::size_t target = next_waypoint_;
  while (target > nearest + 1 && !line_clear(p, path_[target], shared)) --target;
  // No reachable point, or only one at the robot itself (it would turn on the spot): push on.
  if (!line_clear(p, path_[target], shared) ||
      (target != next_waypoint_ && (path_[target] - p).norm() < 0.5 * c.lookahead_m)) {
    target = next_waypoint_;
  }
  const Vec2 to = path_[target] - p;
  const double error = wrap_angle(std::atan2(to.y(), to.x()) - pose_.yaw());
  BodyVelocity u;
  u.w_rad_s = std::clamp(c.heading_gain * error, -d.max_turn_rate_rad_s, d.max_turn_rate_rad_s);
  if (std::abs(error) <= c.turn_in_place_rad) {
    u.v_m_s = d.max_speed_m_s * std::max(0.0, std::cos(error));
    if (next_waypoint_ + 1 == path_.size()) {
      u.v_m_s = std::min(u.v_m_s, kFinalApproachMinSpeed + kFinalApproachGain * to.norm());
    }
  }
  return u;
}

BodyVelocity RobotSim::back_off(const SharedWorld& shared) const {
  // Move up the clearance gradient, forwards or backwards, whichever needs less turning.
  const GridMap<float>& clearance = shared.clearance_m;
  const CellIndex c = clearance.limits().cell_of(pose_.translation());
  auto at = [&](int dx, int dy) {
    return static_cast<double>(clearance.get({c.x + dx, c.y + dy}).value_or(0.0f));
  };
  const Vec2 gradient(at(2, 0) - at(-2, 0), at(0, 2) - at(0, -2));
  if (gradient.norm() < 1e-9) return {};
  const Vec2 heading(std::cos(pose_.yaw()), std::sin(pose_.yaw()));
  const double sign = gradient.dot(heading) >= 0.0 ? 1.0 : -1.0;
  const Vec2 way = sign * gradient;
  const double error = wrap_angle(std::atan2(way.y(), way.x()) - pose_.yaw());
  const DriveConfig& d = config_.drive;
  BodyVelocity u;
  u.w_rad_s = std::clamp(config_.controller.heading_gain * error, -d.max_turn_rate_rad_s,
                         d.max_turn_rate_rad_s);
  if (std::abs(error) < kRecoveryAlignRad) u.v_m_s = sign * kRecoverySpeedShare * d.max_speed_m_s;
  return u;
}

BodyVelocity RobotSim::limit(const BodyVelocity& wanted) const {
  const DriveConfig& d = config_.drive;
  BodyVelocity u;
  u.v_m_s =
      step_toward(velocity_.v_m_s, std::clamp(wanted.v_m_s, -d.max_speed_m_s, d.max_speed_m_s),
                  d.max_accel_m_s2 * step_s_);
  u.w_rad_s = step_toward(velocity_.w_rad_s,
                          std::clamp(wanted.w_rad_s, -d.max_turn_rate_rad_s, d.max_turn_rate_rad_s),
                          d.max_turn_accel_rad_s2 * step_s_);
  return u;
}

void RobotSim::update_slip(const SharedWorld& shared) {
  const SlipConfig& s = config_.slip;
  const CellIndex cell = shared.world.slip.limits().cell_of(pose_.translation());
  const bool loose = shared.world.slip.get(cell).value_or(0) != 0;
  if (!loose) {
    slipping_ = false;
    return;
  }
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  // Two-state Markov chain whose stationary share of slipping is time_fraction.
  if (slipping_) {
    if (uniform(motion_rng_) < step_s_ / s.mean_episode_s) slipping_ = false;
  } else {
    const double enter = step_s_ * s.time_fraction / ((1.0 - s.time_fraction) * s.mean_episode_s);
    if (uniform(motion_rng_) < enter) {
      slipping_ = true;
      slip_loss_ = std::uniform_real_distribution<double>(s.min_loss, s.max_loss)(motion_rng_);
    }
  }
}

bool RobotSim::collides(const Vec2& p, const SharedWorld& shared) const {
  const MapLimits& limits = shared.clearance_m.limits();
  const CellIndex c = limits.cell_of(p);
  if (!limits.contains(c)) return true;
  return shared.clearance_m.at(c) - 0.5 * limits.resolution_m() < config_.drive.radius_m;
}

void RobotSim::update_traction() {
  // Stationary unit-variance AR(1) (an exactly sampled Ornstein-Uhlenbeck process) per wheel.
  const double keep = std::exp(-step_s_ / config_.slip.correlation_s);
  const double fresh = std::sqrt(1.0 - keep * keep);
  std::normal_distribution<double> unit(0.0, 1.0);
  for (double& z : wheel_variation_) z = keep * z + fresh * unit(traction_rng_);
}

WheelSpeeds RobotSim::drive_wheels(const BodyVelocity& u, BodyVelocity& body) const {
  const SlipConfig& s = config_.slip;
  const WheelSpeeds commanded = wheel_speeds(u, config_.drive.track_width_m);
  WheelSpeeds wheels{};
  std::array<double, 2> ground{};  // left, right: mean contact speed over the ground
  const double turning = 0.5 * std::abs(u.w_rad_s) * config_.drive.track_width_m;
  for (std::size_t i = 0; i < 4; ++i) {
    const double c = commanded[i];
    double contact = 1.0;
    if (slipping_) {
      const double slip =
          std::clamp(slip_loss_ + s.wheel_spread * wheel_variation_[i], 0.0, kMaxWheelSlip);
      wheels[i] = c * (1.0 + s.spin_up * slip);
      contact = 1.0 - slip;
    } else {
      const double sigma =
          s.firm_jitter_m_s + s.firm_jitter_share * std::abs(c) + s.turn_scrub_share * turning;
      // No jitter on a wheel that is not driven (the robot standing still).
      wheels[i] = std::abs(c) > 1e-9 ? c + sigma * wheel_variation_[i] : 0.0;
    }
    ground[is_right(i) ? 1 : 0] += 0.5 * contact * wheels[i];
  }
  // The body is rigid: it moves with the mean ground speed of each side.
  body.v_m_s = 0.5 * (ground[0] + ground[1]);
  body.w_rad_s = (ground[1] - ground[0]) / track_true_m_;
  return wheels;
}

void RobotSim::move(const BodyVelocity& u, const SharedWorld& shared) {
  BodyVelocity body;
  wheel_speed_ = drive_wheels(u, body);
  const Pose2 next = integrate_arc(pose_, body, step_s_);
  const bool was_stuck = stuck_;
  stuck_ = false;
  if (collides(next.translation(), shared)) {
    // Pushing against an obstacle: the body only rotates (round footprint); over the ground
    // each wheel's contact moves with the rotation alone, and the wheel turns faster than that
    // by its share of the blocked motion: a gripping wheel stalls, a loose one spins.
    stuck_ = std::abs(u.v_m_s) > 1e-6;
    if (stuck_ && !was_stuck) {
      std::uniform_real_distribution<double> grip(0.0, config_.slip.stuck_grip_max);
      for (double& g : stuck_grip_) g = grip(traction_rng_);
    }
    if (stuck_) {
      const SlipConfig& s = config_.slip;
      for (std::size_t i = 0; i < 4; ++i) {
        const double ground = (is_right(i) ? 0.5 : -0.5) * body.w_rad_s * track_true_m_;
        const double g =
            std::clamp(stuck_grip_[i] + s.wheel_spread * wheel_variation_[i], 0.0, 1.0);
        wheel_speed_[i] = ground + (wheel_speed_[i] - ground) * (1.0 + s.spin_up) * (1.0 - g);
      }
    }
    pose_ = Pose2(pose_.translation(), next.yaw());
  } else {
    distance_m_ += (next.translation() - pose_.translation()).norm();
    pose_ = next;
  }
  true_turn_rate_ = body.w_rad_s;
  unwrapped_yaw_ += body.w_rad_s * step_s_;
}

void RobotSim::count_wheels(const WheelSpeeds& wheels) {
  const OdometryNoise& noise = config_.encoders.noise;
  std::normal_distribution<double> unit(0.0, 1.0);
  const BodyVelocity spun = body_velocity(wheels, config_.drive.track_width_m);
  const double skid = config_.drive.track_width_m * noise.turn_sigma_rad *
                      std::sqrt(std::abs(spun.w_rad_s) * step_s_) * unit(encoder_rng_);
  for (std::size_t i = 0; i < 4; ++i) {
    const double travel = wheels[i] * step_s_;
    wheel_travel_m_[i] += travel * (1.0 + wheel_scale_[i]) +
                          noise.wheel_sigma_m * std::sqrt(std::abs(travel)) * unit(encoder_rng_) +
                          (is_right(i) ? 0.5 : -0.5) * skid;
  }
}

void RobotSim::read_hf(double t_s, SharedWorld& shared) {
  const HfReaderConfig& hf = config_.hf;
  const Vec2 centre = (pose_ * hf.T_robot_antenna).translation();
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  shared.hf_index.within(centre, 0.5 * hf.antenna_size_m.norm(), nearby_);
  for (const std::uint32_t i : nearby_) {
    const world::HfTag& tag = shared.world.hf_tags[i];
    if (!hf_antenna_covers(hf, pose_, tag.position) || uniform(hf_rng_) >= hf.read_p) continue;
    run_.hf_reads.push_back({t_s, tag.id});
    if (std::find(known_ids_.begin(), known_ids_.end(), tag.id.value) == known_ids_.end()) {
      known_ids_.push_back(tag.id.value);
      known_tags_.push_back(tag.position);
    }
  }
}

void RobotSim::maybe_drop(double t_s, SharedWorld& shared) {
  const TagDropperConfig& dropper = config_.dropper;
  if (tags_left_ <= 0 || !last_scan_) return;
  int local = 0;
  for (const Vec2& tag : known_tags_) {
    const double d = (tag - pose_.translation()).norm();
    if (d < dropper.min_spacing_m) return;
    if (d < dropper.density_radius_m) ++local;
  }
  const SideObstacles sides =
      side_obstacles(*last_scan_, config_.laser.T_robot_laser, dropper.side_range_m);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  if (uniform(hf_rng_) >= drop_probability(dropper, local, sides)) return;
  const world::HfTag tag{TagId{shared.next_tag_id++},
                         (pose_ * dropper.T_robot_dropper).translation()};
  shared.world.hf_tags.push_back(tag);
  shared.hf_index.insert(tag.position);
  run_.hf_drops.push_back({t_s, tag.id});
  known_ids_.push_back(tag.id.value);
  known_tags_.push_back(tag.position);
  --tags_left_;
}

void RobotSim::record(double t_s, SharedWorld& shared) {
  if (encoder_timer_.fires(t_s)) {
    WheelTicks ticks;
    ticks.t_s = t_s;
    for (std::size_t i = 0; i < 4; ++i) {
      ticks.ticks[i] = std::llround(wheel_travel_m_[i] * config_.encoders.ticks_per_metre);
    }
    run_.wheel_ticks.push_back(ticks);
    run_.odometry.push_back({t_s, odometry_.update(ticks)});
    run_.truth.push_back({t_s, pose_, slipping_, stuck_});
  }
  if (imu_ && imu_timer_.fires(t_s)) {
    run_.imu.push_back(imu_->read(t_s, unwrapped_yaw_, true_turn_rate_, imu_rng_));
  }
  if (config_.laser.enabled && laser_timer_.fires(t_s)) {
    last_scan_ = simulate_scan(shared.world, pose_, config_.laser, t_s, laser_rng_);
    run_.scans.push_back(*last_scan_);
  }
  if (config_.hf.enabled && hf_timer_.fires(t_s)) read_hf(t_s, shared);
  if (uhf_ && uhf_timer_.fires(t_s)) {
    run_.uhf_inquiries.push_back(uhf_->inquire(shared.world, pose_, t_s, uhf_rng_));
  }
}

void RobotSim::step(std::int64_t step, SharedWorld& shared) {
  if (!started(step)) return;
  const std::int64_t k = step - start_step_;
  const double t_s = static_cast<double>(k) * step_s_;
  record(t_s, shared);
  velocity_ = limit(recovery_left_s_ > 0.0 ? back_off(shared) : command(shared));
  update_slip(shared);
  update_traction();
  const Vec2 before = pose_.translation();
  move(velocity_, shared);
  count_wheels(wheel_speed_);
  if (imu_) imu_->advance(step_s_, imu_rng_);
  if (recovery_left_s_ > 0.0) {
    recovery_left_s_ -= step_s_;
    // Not yet clear of the obstacle (backing off slowly, e.g. on loose ground): keep going.
    const float room = shared.clearance_m.get(shared.clearance_m.limits().cell_of(pose_.translation()))
                           .value_or(0.0f);
    if (recovery_left_s_ <= 0.0 && recovery_extra_s_ > 0.0 &&
        room < config_.drive.radius_m + kRecoveryClearanceM) {
      recovery_left_s_ = step_s_;
      recovery_extra_s_ -= step_s_;
    }
  }
  stuck_s_ = stuck_ ? stuck_s_ + step_s_ : 0.0;
  if (stuck_s_ >= config_.controller.stuck_timeout_s) {
    stuck_s_ = 0.0;
    recovery_left_s_ = config_.controller.recovery_s;
    recovery_extra_s_ = kRecoveryExtraShare * config_.controller.recovery_s;
    if (++recoveries_here_ >= kRecoveriesBeforeSkip) {
      while (next_waypoint_ + 1 < path_.size() &&
             (path_[next_waypoint_] - pose_.translation()).norm() < kSkipDistanceM) {
        ++next_waypoint_;
      }
      // Stuck at the end of the path: give up on the goal.
      if (next_waypoint_ + 1 >= path_.size()) next_waypoint_ = path_.size();
      recoveries_here_ = 0;
    }
  }
  if (config_.dropper.enabled) {
    since_drop_check_m_ += (pose_.translation() - before).norm();
    if (since_drop_check_m_ >= config_.dropper.check_every_m) {
      since_drop_check_m_ = 0.0;
      maybe_drop(t_s, shared);
    }
  }
}

}  // namespace rfidslam::sim
