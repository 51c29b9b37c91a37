// Whole-robot simulation: following waypoints, rates, slip zones, getting stuck, odometry noise
// levels, determinism and several robots sharing dropped tags.
#include "rfidslam/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <set>

#include "rfidslam/sim/odometry_error.hpp"
#include "test_support.hpp"
#include "test_worlds.hpp"

namespace rfidslam::sim {
namespace {

using testing::make_room;
using testing::paint;
using testing::paint_slip;

RobotConfig bare_robot(OdometryNoiseLevel level = OdometryNoiseLevel::kClean) {
  RobotConfig r = robot_preset(std::string(to_string(level)));
  r.laser.enabled = false;
  r.uhf.enabled = false;
  r.hf.enabled = false;
  r.dropper.enabled = false;
  return r;
}

// A rectangle loop inside a room, repeated `laps` times.
std::vector<Vec2> laps(const Vec2& lo, const Vec2& hi, int n) {
  std::vector<Vec2> path;
  for (int i = 0; i < n; ++i) {
    path.emplace_back(hi.x(), lo.y());
    path.push_back(hi);
    path.emplace_back(lo.x(), hi.y());
    path.push_back(lo);
  }
  return path;
}

TEST(Simulation, ReachesWaypointsAtSensorRates) {
  const world::World room = make_room(6.0, 6.0);
  RobotConfig robot = robot_preset("default");
  const rfidslam::Run run = simulate_robot(room, robot, Pose2(1.0, 1.0, 0.0),
                                           {Vec2(5.0, 1.0), Vec2(5.0, 5.0)}, SimulationConfig{});
  ASSERT_FALSE(run.truth.empty());
  EXPECT_LT((run.truth.back().pose.translation() - Vec2(5.0, 5.0)).norm(), 0.2);
  const double duration = run.truth.back().t_s;
  EXPECT_GT(duration, 8.0 / robot.drive.max_speed_m_s);
  EXPECT_NEAR(static_cast<double>(run.wheel_ticks.size()), duration * 50.0 + 1, 1.0);
  EXPECT_NEAR(static_cast<double>(run.imu.size()), duration * 50.0 + 1, 1.0);
  EXPECT_NEAR(static_cast<double>(run.scans.size()), duration * 10.0 + 1, 1.0);
  EXPECT_NEAR(static_cast<double>(run.uhf_inquiries.size()), duration * 4.0 + 1, 1.0);
  EXPECT_EQ(run.odometry.size(), run.truth.size());
  EXPECT_EQ(run.info.robot_description.T_robot_uhf_antennas.size(), 4U);
  for (std::size_t i = 1; i < run.truth.size(); ++i) {
    const double step =
        (run.truth[i].pose.translation() - run.truth[i - 1].pose.translation()).norm();
    // The limit is on the commanded speed; motor speed ripple on firm ground (sigma 1.4 % of
    // a wheel's speed at full speed, docs/simulation.md) lets the body exceed it slightly.
    EXPECT_LE(step, robot.drive.max_speed_m_s * 0.02 * 1.05);
  }
}

TEST(Simulation, CleanOdometryFollowsTruth) {
  const world::World room = make_room(8.0, 8.0);
  const rfidslam::Run run =
      simulate_robot(room, bare_robot(), Pose2(1.0, 1.0, 0.0),
                     laps(Vec2(1.0, 1.0), Vec2(7.0, 7.0), 2), SimulationConfig{});
  const std::vector<StampedPose> truth = truth_poses(run);
  const OdometryDrift drift = odometry_drift(truth, run.odometry);
  EXPECT_GT(drift.segments, 40);
  EXPECT_LT(drift.translation_per_m, 0.005);
  EXPECT_LT(drift.rotation_per_m, deg_to_rad(0.3));
}

TEST(Simulation, SlipZonesSlipAtTheDocumentedRate) {
  world::World hall = make_room(40.0, 2.0);
  paint_slip(hall, Vec2(0.0, 0.0), Vec2(41.0, 3.0));
  const RobotConfig robot = bare_robot();
  const rfidslam::Run run =
      simulate_robot(hall, robot, Pose2(0.6, 1.05, 0.0), {Vec2(39.5, 1.05)}, SimulationConfig{});
  int slipping = 0;
  for (const TruthState& s : run.truth) slipping += s.slipping ? 1 : 0;
  const double share = static_cast<double>(slipping) / static_cast<double>(run.truth.size());
  // Episodes of 0.8 s over ~150 s: the share's standard error is about 0.06.
  EXPECT_NEAR(share, robot.slip.time_fraction, 0.15);
  // The encoders claim more travel than the body made.
  // (Path length: the wheels of one side spinning faster also corrupt the odometry heading.)
  const std::vector<StampedPose> truth = truth_poses(run);
  double odometry_m = 0.0;
  for (std::size_t i = 1; i < run.odometry.size(); ++i) {
    odometry_m +=
        (run.odometry[i].pose.translation() - run.odometry[i - 1].pose.translation()).norm();
  }
  EXPECT_GT(odometry_m, 38.9 * 1.4);
  EXPECT_NEAR(truth.back().pose.x(), 39.5, 0.2);
}

// Front-rear disagreement |v_FL - v_RL| + |v_FR - v_RR| [m/s] of the wheels at every tick record
// over the preceding `window` records (0 for the first ones). Kinematically zero for a rigid
// skid-steer body, so it measures slip alone (Kleiner's left and right features).
std::vector<double> front_rear_disagreement(const rfidslam::Run& run, double ticks_per_m,
                                            std::size_t window) {
  std::vector<double> out(run.wheel_ticks.size(), 0.0);
  for (std::size_t i = window; i < run.wheel_ticks.size(); ++i) {
    const WheelTicks& a = run.wheel_ticks[i - window];
    const WheelTicks& b = run.wheel_ticks[i];
    const double dt = b.t_s - a.t_s;
    auto v = [&](Wheel w) {
      const auto k = static_cast<std::size_t>(w);
      return static_cast<double>(b.ticks[k] - a.ticks[k]) / ticks_per_m / dt;
    };
    out[i] = std::abs(v(Wheel::kFrontLeft) - v(Wheel::kRearLeft)) +
             std::abs(v(Wheel::kFrontRight) - v(Wheel::kRearRight));
  }
  return out;
}

struct Sample {
  double mean = 0.0;
  double variance = 0.0;
  std::size_t n = 0;
};

Sample sample_of(const std::vector<double>& x) {
  Sample s;
  s.n = x.size();
  for (const double v : x) s.mean += v / static_cast<double>(x.size());
  for (const double v : x) s.variance += (v - s.mean) * (v - s.mean);
  s.variance /= static_cast<double>(x.size() - 1);
  return s;
}

TEST(Simulation, WheelsDisagreeWhileSlipping) {
  // Laps of a 10 x 10 m room whose right half is loose ground; the default robot (medium
  // encoder noise). Records are labelled by truth; only windows with one label throughout count.
  world::World room = make_room(12.0, 12.0);
  paint_slip(room, Vec2(6.0, 0.0), Vec2(13.0, 13.0));
  RobotConfig robot = bare_robot(OdometryNoiseLevel::kMedium);
  SimulationConfig config;
  config.seed = 11;
  const rfidslam::Run run = simulate_robot(room, robot, Pose2(1.0, 1.0, 0.0),
                                           laps(Vec2(1.0, 1.0), Vec2(11.0, 11.0), 3), config);
  const std::size_t window = 10;  // 0.2 s at 50 Hz
  const std::vector<double> d =
      front_rear_disagreement(run, robot.encoders.ticks_per_metre, window);
  ASSERT_EQ(d.size(), run.truth.size());
  std::vector<double> slipping, firm;
  int loose_records = 0, loose_slipping = 0;
  for (std::size_t i = window; i < d.size(); ++i) {
    const Vec2 p = run.truth[i].pose.translation();
    if (room.slip.get(room.slip.limits().cell_of(p)).value_or(0) != 0) {
      ++loose_records;
      loose_slipping += run.truth[i].slipping ? 1 : 0;
    }
    bool same = true;
    for (std::size_t k = i - window; k <= i; ++k) {
      same = same && run.truth[k].slipping == run.truth[i].slipping && !run.truth[k].stuck;
    }
    if (same) (run.truth[i].slipping ? slipping : firm).push_back(d[i]);
  }
  // The documented rate: half the time on loose ground (episodes of 0.8 s; ~20 000 records on
  // loose ground, so the share's standard error is about 0.03).
  ASSERT_GT(loose_records, 5000);
  EXPECT_NEAR(static_cast<double>(loose_slipping) / loose_records, robot.slip.time_fraction, 0.1);
  ASSERT_GT(slipping.size(), 1000U);
  ASSERT_GT(firm.size(), 1000U);
  const Sample s = sample_of(slipping);
  const Sample f = sample_of(firm);
  // Welch's t statistic: slipping windows disagree far more than firm ones.
  const double t = (s.mean - f.mean) / std::sqrt(s.variance / static_cast<double>(s.n) +
                                                  f.variance / static_cast<double>(f.n));
  EXPECT_GT(t, 20.0) << "slipping " << s.mean << " firm " << f.mean;
  std::cout << "slipping " << s.mean << " m/s (" << s.n << "), firm " << f.mean << " m/s ("
            << f.n << "), t " << t << ", loose-ground slip share "
            << static_cast<double>(loose_slipping) / loose_records << "\n";
  EXPECT_GT(s.mean, 3.0 * f.mean);
  // On firm ground the wheels agree up to noise (mostly the medium level's encoder noise,
  // 0.008 m per sqrt(m) per wheel: about 0.03 m/s over 0.2 s windows).
  EXPECT_LT(f.mean, 0.05);
}

TEST(Simulation, NoSlipOnFirmGround) {
  const world::World hall = make_room(10.0, 2.0);
  const rfidslam::Run run = simulate_robot(hall, bare_robot(), Pose2(0.6, 1.05, 0.0),
                                           {Vec2(9.5, 1.05)}, SimulationConfig{});
  for (const TruthState& s : run.truth) ASSERT_FALSE(s.slipping);
}

TEST(Simulation, PushingAgainstAnObstacleGetsStuck) {
  world::World hall = make_room(10.0, 2.0);
  paint(hall, Vec2(5.0, 0.0), Vec2(5.5, 2.1), world::Material::kObstacle);
  SimulationConfig config;
  config.max_time_s = 60.0;
  const rfidslam::Run run =
      simulate_robot(hall, bare_robot(), Pose2(1.0, 1.05, 0.0), {Vec2(9.0, 1.05)}, config);
  int stuck = 0;
  for (const TruthState& s : run.truth) {
    stuck += s.stuck ? 1 : 0;
    ASSERT_LT(s.pose.x(), 5.0 - 0.2);  // never inside the obstacle
  }
  EXPECT_GT(stuck, 50);
  // While stuck the wheels keep turning: odometry claims to be past the obstacle.
  const double odometry_x = run.odometry.back().pose.x();
  EXPECT_GT(odometry_x, run.truth.back().pose.x() + 0.5);
  // ... at different rates: a gripping wheel stalls, a loose one spins.
  const std::vector<double> d = front_rear_disagreement(run, 2000.0, 10);
  double stuck_sum = 0.0, free_sum = 0.0;
  int stuck_n = 0, free_n = 0;
  for (std::size_t i = 10; i < d.size(); ++i) {
    bool all_stuck = true, none_stuck = true;
    for (std::size_t k = i - 10; k <= i; ++k) {
      all_stuck = all_stuck && run.truth[k].stuck;
      none_stuck = none_stuck && !run.truth[k].stuck;
    }
    if (all_stuck) {
      stuck_sum += d[i];
      ++stuck_n;
    }
    if (none_stuck) {
      free_sum += d[i];
      ++free_n;
    }
  }
  ASSERT_GT(stuck_n, 20);
  ASSERT_GT(free_n, 100);
  EXPECT_GT(stuck_sum / stuck_n, 3.0 * free_sum / free_n);
}

TEST(Simulation, PassesDoorsOnLooseGroundWithoutPushingTheJambs) {
  // A 0.9 m door in a wall across a room whose floor is loose everywhere; the path goes through
  // the door's middle and back, laps of it. Slip yaws the body off the path, but the follower
  // aims only at path points it can reach straight, so it hardly ever pushes a jamb.
  world::World room = make_room(8.0, 8.0);
  paint(room, Vec2(0.0, 3.9), Vec2(3.55, 4.1), world::Material::kWall);
  paint(room, Vec2(4.45, 3.9), Vec2(9.0, 4.1), world::Material::kWall);
  paint_slip(room, Vec2(0.0, 0.0), Vec2(9.0, 9.0));
  // Close along the wall (0.3 m from it: 5 cm of room), a sharp turn into the door.
  std::vector<Vec2> path;
  for (int lap = 0; lap < 6; ++lap) {
    for (double x = 1.6; x <= 4.0; x += 0.2) path.emplace_back(x, 3.6);
    for (double y = 3.8; y <= 6.0; y += 0.2) path.emplace_back(4.0, y);
    for (double y = 5.8; y >= 3.6; y -= 0.2) path.emplace_back(4.0, y);
    for (double x = 3.8; x >= 1.5; x -= 0.2) path.emplace_back(x, 3.6);
  }
  SimulationConfig config;
  config.seed = 5;
  const rfidslam::Run run =
      simulate_robot(room, bare_robot(), Pose2(1.5, 3.6, 0.0), path, config);
  int stuck = 0;
  int slipping = 0;
  for (const TruthState& s : run.truth) {
    stuck += s.stuck ? 1 : 0;
    slipping += s.slipping ? 1 : 0;
  }
  const double n = static_cast<double>(run.truth.size());
  EXPECT_GT(slipping / n, 0.3);
  EXPECT_LT(stuck / n, 0.02) << stuck << " of " << run.truth.size();
  EXPECT_LT((run.truth.back().pose.translation() - Vec2(1.5, 3.6)).norm(), 0.3);
}

TEST(Simulation, NoiseLevelsSpanCleanToWorseThanIntel) {
  // Intel lab robot, raw vs corrected poses over 1 m segments (docs/simulation.md):
  // 0.070 m/m and 3.5 deg/m. The worst level must be no better.
  const world::World room = make_room(10.0, 10.0);
  std::vector<OdometryDrift> drifts;
  for (const OdometryNoiseLevel level : kOdometryNoiseLevels) {
    const rfidslam::Run run =
        simulate_robot(room, bare_robot(level), Pose2(1.0, 1.0, 0.0),
                       laps(Vec2(1.0, 1.0), Vec2(9.0, 9.0), 3), SimulationConfig{});
    drifts.push_back(odometry_drift(truth_poses(run), run.odometry));
  }
  for (std::size_t i = 1; i < drifts.size(); ++i) {
    EXPECT_GT(drifts[i].translation_per_m, drifts[i - 1].translation_per_m) << i;
    EXPECT_GT(drifts[i].rotation_per_m, drifts[i - 1].rotation_per_m) << i;
  }
  EXPECT_LT(drifts.front().translation_per_m, 0.005);
  EXPECT_GE(drifts.back().translation_per_m, 0.070);
  EXPECT_GE(drifts.back().rotation_per_m, deg_to_rad(3.5));
}

TEST(Simulation, SameSeedSameRun) {
  world::World room = make_room(6.0, 6.0);
  room.uhf_tags.push_back({TagId{1}, Vec2(3.0, 0.1), kPi / 2});
  room.uhf_tags.push_back({TagId{2}, Vec2(0.1, 3.0), 0.0});
  paint_slip(room, Vec2(2.0, 2.0), Vec2(4.0, 4.0));
  auto simulate = [&](std::uint64_t seed) {
    SimulationConfig config;
    config.seed = seed;
    return simulate_robot(room, robot_preset("bad"), Pose2(1.0, 1.0, 0.0),
                          laps(Vec2(1.0, 1.0), Vec2(5.0, 5.0), 1), config);
  };
  const rfidslam::Run a = simulate(3);
  const rfidslam::Run b = simulate(3);
  const rfidslam::Run c = simulate(4);
  ASSERT_EQ(a.wheel_ticks.size(), b.wheel_ticks.size());
  for (std::size_t i = 0; i < a.wheel_ticks.size(); ++i) {
    ASSERT_EQ(a.wheel_ticks[i].ticks, b.wheel_ticks[i].ticks);
  }
  for (std::size_t i = 0; i < a.scans.size(); ++i)
    ASSERT_EQ(a.scans[i].ranges_m, b.scans[i].ranges_m);
  ASSERT_EQ(a.uhf_inquiries.size(), b.uhf_inquiries.size());
  for (std::size_t i = 0; i < a.uhf_inquiries.size(); ++i) {
    for (std::size_t k = 0; k < 4; ++k) {
      const auto& x = a.uhf_inquiries[i].antennas[k].tags;
      const auto& y = b.uhf_inquiries[i].antennas[k].tags;
      ASSERT_EQ(x.size(), y.size());
      for (std::size_t j = 0; j < x.size(); ++j) ASSERT_EQ(x[j].count, y[j].count);
    }
  }
  EXPECT_NE(a.wheel_ticks.back().ticks, c.wheel_ticks.back().ticks);
}

TEST(Simulation, RobotsShareDroppedTags) {
  world::World corridor = make_room(20.0, 1.2);
  Simulation sim(corridor, SimulationConfig{});
  RobotConfig dropper = robot_preset("default");
  dropper.uhf.enabled = false;
  RobotConfig reader = dropper;
  reader.dropper.enabled = false;
  const RobotId first = sim.add_robot(dropper, Pose2(0.6, 0.65, 0.0));
  const RobotId second = sim.add_robot(reader, Pose2(0.6, 0.65, 0.0), 60.0);
  sim.set_path(first, {Vec2(19.5, 0.65)});
  sim.set_path(second, {Vec2(19.5, 0.65)});
  sim.run_until_idle();
  const std::vector<rfidslam::Run> runs = sim.take_runs();
  ASSERT_EQ(runs.size(), 2U);
  EXPECT_GE(runs[0].hf_drops.size(), 3U);
  EXPECT_LE(runs[0].hf_drops.size(), 20U);
  EXPECT_TRUE(runs[1].hf_drops.empty());
  // The second robot reads the first one's tags (read_p 0.95 per poll, several polls per pass).
  std::set<std::uint64_t> read;
  for (const HfTagRead& r : runs[1].hf_reads) read.insert(r.tag.value);
  EXPECT_GE(read.size(), runs[0].hf_drops.size() - 1);
  EXPECT_EQ(runs[0].tag_truth.size(), runs[0].hf_drops.size());
  EXPECT_EQ(runs[1].info.robot.value, 1U);
  EXPECT_THROW(sim.add_robot(reader, Pose2(-5.0, 0.0, 0.0)), std::invalid_argument);
}

}  // namespace
}  // namespace rfidslam::sim
