// Test worlds for the tracking tests: walls as line segments, laser scans by analytic ray
// casting, and runs (wheel ticks, truth, scans) along a known trajectory.
#pragma once

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "rfidslam/core/run_data.hpp"

namespace rfidslam::tracking::testing {

struct Segment {
  Vec2 a;
  Vec2 b;
};

/// A 10 x 6 m room with an inner 1 x 2 m block and a diagonal wall: no symmetry to alias.
inline std::vector<Segment> test_room() {
  const auto box = [](double x0, double y0, double x1, double y1) {
    return std::vector<Segment>{{{x0, y0}, {x1, y0}}, {{x1, y0}, {x1, y1}},
                                {{x1, y1}, {x0, y1}}, {{x0, y1}, {x0, y0}}};
  };
  std::vector<Segment> walls = box(-5, -3, 5, 3);
  for (const Segment& s : box(1.0, -0.5, 2.0, 1.5)) walls.push_back(s);
  walls.push_back({{-4.0, 2.0}, {-2.5, 3.0}});
  walls.push_back({{-3.0, -3.0}, {-3.0, -1.8}});
  return walls;
}

/// A 6 x 4 m room (a 4 m laser sees walls in every direction) with a block and a stub.
inline std::vector<Segment> small_room() {
  std::vector<Segment> walls{{{-3, -2}, {3, -2}}, {{3, -2}, {3, 2}}, {{3, 2}, {-3, 2}},
                             {{-3, 2}, {-3, -2}}, {{-1, 0.5}, {0, 0.5}}, {{0, 0.5}, {0, 1.2}},
                             {{0, 1.2}, {-1, 1.2}}, {{-1, 1.2}, {-1, 0.5}}, {{-2.8, 1.2}, {-2, 2}},
                             {{1.8, -2}, {1.8, -1.6}}};
  return walls;
}

/// A long corridor along x, 2 m wide: scan matching is ambiguous along it.
inline std::vector<Segment> test_corridor() {
  return {{{-50, -1}, {50, -1}}, {{-50, 1}, {50, 1}}};
}

inline double cast(const std::vector<Segment>& walls, const Vec2& o, double angle, double max_range) {
  const Vec2 d(std::cos(angle), std::sin(angle));
  double best = max_range;
  for (const Segment& s : walls) {
    const Vec2 e = s.b - s.a;
    const double den = d.x() * e.y() - d.y() * e.x();
    if (std::abs(den) < 1e-12) continue;
    const Vec2 w = s.a - o;
    const double t = (w.x() * e.y() - w.y() * e.x()) / den;  // along the ray
    const double u = (w.x() * d.y() - w.y() * d.x()) / den;  // along the segment
    if (t > 0.0 && u >= 0.0 && u <= 1.0) best = std::min(best, t);
  }
  return best;
}

/// A Hokuyo-like scan (240 deg, `beams` beams, 4 m) from the laser at robot pose `T`.
inline LaserScan make_scan(const std::vector<Segment>& walls, const Pose2& T_world_robot,
                           const Pose2& T_robot_laser, int beams = 682, double max_range = 4.0,
                           double noise_m = 0.0, std::mt19937_64* rng = nullptr) {
  LaserScan scan;
  scan.angle_min_rad = -deg_to_rad(120.0);
  scan.angle_increment_rad = deg_to_rad(240.0) / (beams - 1);
  scan.range_max_m = max_range;
  const Pose2 T = T_world_robot * T_robot_laser;
  std::normal_distribution<double> n(0.0, noise_m);
  for (int i = 0; i < beams; ++i) {
    const double a = T.yaw() + scan.angle_min_rad + i * scan.angle_increment_rad;
    double r = cast(walls, T.translation(), a, max_range);
    if (r < max_range && rng != nullptr && noise_m > 0.0) r = std::min(max_range, r + n(*rng));
    scan.ranges_m.push_back(static_cast<float>(r));
  }
  return scan;
}

inline RobotDescription test_robot() {
  RobotDescription r;
  r.ticks_per_metre = 2000.0;
  r.track_width_m = 0.4;
  r.wheelbase_m = 0.3;
  r.T_robot_laser = Pose2(0.15, 0.0, 0.0);
  return r;
}

/// Wheel travel per step for body motion (v, w) over dt on a skid-steer of track B.
inline void add_ticks(std::vector<WheelTicks>& ticks, std::array<double, 4>& travel, double t,
                      double v, double w, double dt, double track, double tpm,
                      const std::array<double, 4>& extra = {}) {
  const double left = (v - 0.5 * w * track) * dt;
  const double right = (v + 0.5 * w * track) * dt;
  travel[0] += left + extra[0];
  travel[1] += right + extra[1];
  travel[2] += left + extra[2];
  travel[3] += right + extra[3];
  WheelTicks k{.t_s = t};
  for (std::size_t i = 0; i < 4; ++i) k.ticks[i] = std::llround(travel[i] * tpm);
  ticks.push_back(k);
}

}  // namespace rfidslam::tracking::testing

namespace rfidslam::tracking::testing {

/// A drive command held for duration_s.
struct Command {
  double v_m_s = 0.0;
  double w_rad_s = 0.0;
  double duration_s = 0.0;
  bool slip = false;  ///< wheels turn as commanded, the body stands still, front-left spins
};

struct DriveOptions {
  double dt_s = 0.02;
  int scan_every = 5;                 ///< steps between scans; 0 = no scans
  double wheel_scale_error = 0.0;     ///< encoders report (1 + e) of the true travel
  double track_error = 0.0;           ///< encoder track is (1 + e) of the true one
  bool imu = false;
  const std::vector<Segment>* walls = nullptr;
};

/// A run along the commands from `start`, with exact (or biased) ticks, truth and scans.
inline Run drive(const std::vector<Command>& commands, const Pose2& start, const DriveOptions& o) {
  Run run;
  run.info.robot_description = test_robot();
  const double tpm = run.info.robot_description.ticks_per_metre;
  const double track = run.info.robot_description.track_width_m * (1.0 + o.track_error);
  std::array<double, 4> travel{};
  Pose2 pose = start;
  double t = 0.0;
  double yaw = start.yaw();
  int step = 0;
  const auto sense = [&](bool slipping) {
    run.truth.push_back({t, pose, slipping, false});
    if (o.imu) run.imu.push_back({t, wrap_angle(yaw - start.yaw()), 0.0});
    if (o.walls != nullptr && o.scan_every > 0 && step % o.scan_every == 0) {
      LaserScan s = make_scan(*o.walls, pose, run.info.robot_description.T_robot_laser);
      s.t_s = t + 1e-4;
      run.scans.push_back(std::move(s));
    }
  };
  add_ticks(run.wheel_ticks, travel, t, 0.0, 0.0, 0.0, track, tpm);
  sense(false);
  for (const Command& c : commands) {
    const int n = static_cast<int>(std::lround(c.duration_s / o.dt_s));
    for (int i = 0; i < n; ++i) {
      t += o.dt_s;
      ++step;
      const double v = c.v_m_s * (1.0 + o.wheel_scale_error);
      const std::array<double, 4> spin = c.slip ? std::array<double, 4>{0.3 * o.dt_s, 0, 0, 0}
                                                : std::array<double, 4>{};
      add_ticks(run.wheel_ticks, travel, t, v, c.w_rad_s * (1.0 + o.wheel_scale_error), o.dt_s, track, tpm, spin);
      if (!c.slip) {
        pose = pose * Pose2::exp(Vec3(c.v_m_s * o.dt_s, 0.0, c.w_rad_s * o.dt_s));
        yaw += c.w_rad_s * o.dt_s;
      }
      sense(c.slip);
    }
  }
  // Express everything relative to the start pose: the tracker starts at the origin.
  const Pose2 inv = start.inverse();
  for (TruthState& s : run.truth) s.pose = inv * s.pose;
  return run;
}

}  // namespace rfidslam::tracking::testing
