// Sensor models: laser against an analytic room, glass, noise; HF footprint; dropping rule;
// IMU noise; UHF reader counts against the configured model (chi-square).
#include "rfidslam/sim/sensors.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"
#include "test_worlds.hpp"

namespace rfidslam::sim {
namespace {

using testing::make_room;
using testing::paint;

LaserConfig noiseless_laser() {
  LaserConfig l;
  l.sigma_near_m = 0.0;
  l.sigma_relative = 0.0;
  l.dropout_p = 0.0;
  return l;
}

// Distance from p along angle a to the boundary of the box [lo, hi] (p inside).
double exit_distance(const Vec2& p, double a, const Vec2& lo, const Vec2& hi) {
  const Vec2 d(std::cos(a), std::sin(a));
  double t = 1e9;
  for (int k = 0; k < 2; ++k) {
    if (d[k] > 1e-12) t = std::min(t, (hi[k] - p[k]) / d[k]);
    if (d[k] < -1e-12) t = std::min(t, (lo[k] - p[k]) / d[k]);
  }
  return t;
}

TEST(Laser, MatchesAnalyticRoom) {
  const world::World room = make_room(3.0, 3.0);
  const LaserConfig laser = noiseless_laser();
  Rng rng(1);
  std::mt19937_64 poses(2);
  std::uniform_real_distribution<double> u(0.6, 2.5);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose2 robot(u(poses), u(poses), 3.0 * u(poses));
    const LaserScan scan = simulate_scan(room, robot, laser, 0.0, rng);
    ASSERT_EQ(scan.ranges_m.size(), 682U);
    EXPECT_NEAR(scan.angle_increment_rad * 681, deg_to_rad(240.0), 1e-12);
    const Pose2 T_world_laser = robot * laser.T_robot_laser;
    for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
      const double a = T_world_laser.yaw() + scan.angle_min_rad +
                       static_cast<double>(i) * scan.angle_increment_rad;
      const double expected = std::min(
          4.0, exit_distance(T_world_laser.translation(), a, Vec2(0.05, 0.05), Vec2(3.05, 3.05)));
      EXPECT_NEAR(scan.ranges_m[i], expected, 1e-4) << "beam " << i;
    }
  }
}

TEST(Laser, GlassAndLowObstaclesLetTheBeamPass) {
  world::World room = make_room(3.0, 3.0);
  paint(room, Vec2(2.0, 0.0), Vec2(2.1, 3.1), world::Material::kGlass);
  paint(room, Vec2(1.8, 0.0), Vec2(1.9, 3.1), world::Material::kObstacle);
  Rng rng(1);
  const LaserConfig laser = noiseless_laser();
  const LaserScan scan = simulate_scan(room, Pose2(1.0, 1.5, 0.0), laser, 0.0, rng);
  const std::size_t forward = 341;  // beam nearest to 0 deg
  const double a = scan.angle_min_rad + forward * scan.angle_increment_rad;
  EXPECT_NEAR(scan.ranges_m[forward], (3.05 - 1.15) / std::cos(a), 1e-3);
}

TEST(Laser, RangeNoiseHasConfiguredSpread) {
  const world::World room = make_room(3.0, 3.0);
  LaserConfig laser;
  laser.dropout_p = 0.0;
  Rng rng(4);
  const Pose2 robot(0.6, 1.55, 0.0);
  const double truth = 3.05 - 0.75;
  double sum = 0.0;
  double sum2 = 0.0;
  constexpr int kScans = 400;
  for (int k = 0; k < kScans; ++k) {
    const double r = simulate_scan(room, robot, laser, 0.0, rng).ranges_m[341];
    sum += r;
    sum2 += r * r;
  }
  const double mean = sum / kScans;
  const double sd = std::sqrt(sum2 / kScans - mean * mean);
  const double a = -deg_to_rad(120.0) + 341 * deg_to_rad(240.0) / 681;
  EXPECT_NEAR(mean, truth / std::cos(a), 0.005);
  EXPECT_NEAR(sd, 0.01 * truth, 0.004);
}

TEST(HfReader, AntennaFootprintIsARotatedRectangle) {
  HfReaderConfig hf;
  hf.antenna_size_m = Vec2(0.2, 0.4);
  const Pose2 robot(1.0, 1.0, kPi / 2);  // heading +y: along = y, across = x
  EXPECT_TRUE(hf_antenna_covers(hf, robot, Vec2(1.0, 1.0)));
  EXPECT_TRUE(hf_antenna_covers(hf, robot, Vec2(1.19, 1.09)));
  EXPECT_FALSE(hf_antenna_covers(hf, robot, Vec2(1.0, 1.11)));
  EXPECT_FALSE(hf_antenna_covers(hf, robot, Vec2(1.21, 1.0)));
}

TEST(TagDropper, PrefersNarrowTagFreePlaces) {
  const TagDropperConfig d;
  const SideObstacles corridor{1.0, 1.0};
  const SideObstacles open{0.0, 0.0};
  EXPECT_NEAR(drop_probability(d, 0, corridor), d.base_p, 1e-12);
  EXPECT_LT(drop_probability(d, 0, open), drop_probability(d, 0, corridor));
  EXPECT_LT(drop_probability(d, 2, corridor), drop_probability(d, 0, corridor));
  EXPECT_LT(drop_probability(d, 0, SideObstacles{1.0, 0.0}), drop_probability(d, 0, corridor));
}

TEST(TagDropper, SeesCorridorWallsWithTheLaser) {
  world::World corridor = make_room(6.0, 1.0);
  Rng rng(1);
  const LaserConfig laser = noiseless_laser();
  const SideObstacles near = side_obstacles(
      simulate_scan(corridor, Pose2(3.0, 0.55, 0.0), laser, 0, rng), laser.T_robot_laser, 1.5);
  EXPECT_GT(near.left, 0.9);
  EXPECT_GT(near.right, 0.9);
  const world::World hall = make_room(8.0, 8.0);
  const SideObstacles far = side_obstacles(simulate_scan(hall, Pose2(4.0, 4.0, 0.0), laser, 0, rng),
                                           laser.T_robot_laser, 1.5);
  EXPECT_EQ(far.left, 0.0);
  EXPECT_EQ(far.right, 0.0);
}

TEST(Imu, NoiseAndDriftAsConfigured) {
  ImuConfig c;
  c.bias_sigma_rad_s = 0.0;
  c.bias_walk_rad_s_sqrt_s = 0.0;
  c.offset_sigma_rad = 0.0;
  Rng rng(9);
  ImuModel imu(c, rng);
  double sum2 = 0.0;
  constexpr int kReadings = 5000;
  for (int i = 0; i < kReadings; ++i) {
    imu.advance(0.02, rng);
    const double e = imu.read(0.0, 0.5, 0.0, rng).yaw_rad - 0.5;
    sum2 += e * e;
  }
  EXPECT_NEAR(std::sqrt(sum2 / kReadings), c.yaw_noise_rad, 0.1 * c.yaw_noise_rad);
  EXPECT_EQ(imu.drift_rad(), 0.0);
  // With a bias, the yaw drifts by about bias * t.
  ImuConfig b;
  b.bias_sigma_rad_s = 1e-3;
  b.bias_walk_rad_s_sqrt_s = 0.0;
  b.rate_noise_rad_s = 0.0;
  b.offset_sigma_rad = 0.0;
  Rng rng2(10);
  ImuModel biased(b, rng2);
  for (int i = 0; i < 1000; ++i) biased.advance(0.1, rng2);
  const double rate = biased.read(100.0, 0.0, 0.0, rng2).yaw_rate_rad_s;
  EXPECT_NEAR(biased.drift_rad(), 100.0 * rate, 0.01);
}

TEST(Imu, AbsoluteYawErrorStaysBoundedAtItsConfiguredSpread) {
  // Default IMU (absolute yaw, Kleiner's): the offset is Gauss-Markov, so over many robots its
  // spread after t is offset_sigma sqrt(1 - exp(-2 t / tau)): it does not grow with time.
  const ImuConfig c;
  Rng rng(11);
  constexpr int kRobots = 400;
  std::vector<double> at_tau;
  std::vector<double> at_ten_tau;
  for (int k = 0; k < kRobots; ++k) {
    ImuModel imu(c, rng);
    for (double t = 0.0; t < 10.0 * c.offset_tau_s; t += 1.0) {
      imu.advance(1.0, rng);
      if (std::abs(t + 1.0 - c.offset_tau_s) < 0.5) at_tau.push_back(imu.drift_rad());
    }
    at_ten_tau.push_back(imu.drift_rad());
  }
  const auto rms = [](const std::vector<double>& v) {
    double s = 0.0;
    for (const double x : v) s += x * x;
    return std::sqrt(s / static_cast<double>(v.size()));
  };
  // 400 samples: the RMS is within about 7 % (2 sigma) of its expectation.
  EXPECT_NEAR(rms(at_tau), c.offset_sigma_rad * std::sqrt(1.0 - std::exp(-2.0)),
              0.08 * c.offset_sigma_rad);
  EXPECT_NEAR(rms(at_ten_tau), c.offset_sigma_rad, 0.08 * c.offset_sigma_rad);
}

TEST(UhfReader, CountsMatchConfiguredModelAtOnePlace) {
  // One tag 0.5 m behind antenna 0, in its back lobe (p_back < 1, so the count is not always
  // the maximum): the share of inquiries with each count is Binomial(rounds, p_round) with p
  // from the model at this place's fading and shadowing (chi-square).
  world::World room = make_room(10.0, 10.0);
  UhfReaderConfig reader;
  reader.T_robot_antennas = {Pose2(0.0, 0.0, 0.0)};
  reader.model.reflection_p = 0.0;
  reader.model.mounting_loss_db = 0.0;
  reader.model.mounting_sigma_db = 0.0;
  const Vec2 robot(3.0, 5.0);
  const Vec2 offset(-0.5, 0.1);
  room.uhf_tags.push_back({TagId{7}, robot + offset, 0.0});
  UhfReader uhf(reader, room, 42);
  UhfGeometry g;
  g.distance_m = offset.norm();
  g.bearing_rad = std::atan2(offset.y(), offset.x());
  g.incidence_rad = std::atan2(-offset.y(), -offset.x());
  // The inquiry's fading: small-scale field plus the antenna's shadowing at this place.
  const double p = detection_probability(reader.model, g, 30.0,
                                         uhf.fading_db(0, 0, robot) + uhf.shadowing_db(0, robot));
  ASSERT_GT(p, 0.1);
  ASSERT_LT(p, 0.99);
  const int rounds = reader.model.rounds;
  const double q = round_read_probability(p, rounds);
  Rng rng(5);
  constexpr int kInquiries = 5000;
  std::vector<int> histogram(static_cast<std::size_t>(rounds + 1), 0);
  for (int i = 0; i < kInquiries; ++i) {
    const UhfInquiry inq = uhf.inquire(room, Pose2(robot, 0.0), 0.25 * i, rng);
    const auto& tags = inq.antennas.at(0).tags;
    ++histogram[tags.empty() ? 0 : tags.front().count];
  }
  double chi2 = 0.0;
  for (int k = 0; k <= rounds; ++k) {
    const double expected = kInquiries * std::tgamma(rounds + 1) /
                            (std::tgamma(k + 1) * std::tgamma(rounds - k + 1)) * std::pow(q, k) *
                            std::pow(1.0 - q, rounds - k);
    if (expected < 5.0) continue;
    const double o = histogram[static_cast<std::size_t>(k)];
    chi2 += (o - expected) * (o - expected) / expected;
  }
  EXPECT_LT(chi2, 20.5);  // 5 dof, 99.9 %
}

// One antenna at the robot's centre facing ahead; no fading, shadowing or mounting loss.
UhfReaderConfig one_antenna_without_fading() {
  UhfReaderConfig reader;
  reader.T_robot_antennas = {Pose2(0.0, 0.0, 0.0)};
  reader.model.fading_sigma_db = 0.0;
  reader.model.shadowing_sigma_db = 0.0;
  reader.model.mounting_loss_db = 0.0;
  reader.model.mounting_sigma_db = 0.0;
  return reader;
}

TEST(UhfReader, WallBetweenLowersDetection) {
  world::World room = make_room(10.0, 10.0);
  UhfReaderConfig reader = one_antenna_without_fading();
  reader.model.reflection_p = 0.0;
  room.uhf_tags.push_back({TagId{1}, Vec2(6.0, 5.0), kPi});
  auto share = [&](const world::World& w) {
    UhfReader uhf(reader, w, 1);
    Rng rng(3);
    int hits = 0;
    for (int i = 0; i < 2000; ++i) {
      hits += uhf.inquire(w, Pose2(2.8, 5.0, 0.0), 0.0, rng).antennas[0].tags.empty() ? 0 : 1;
    }
    return hits / 2000.0;
  };
  world::World walled = room;
  paint(walled, Vec2(4.0, 0.0), Vec2(4.1, 10.1), world::Material::kWall);
  EXPECT_GT(share(room), 0.9);
  EXPECT_LT(share(walled), share(room) - 0.2);
}

constexpr int kReflectionInquiries = 20000;

TEST(UhfReader, ReflectionReadsFollowTheLinkBudget) {
  // A tag 2 m behind the antenna, beyond its back lobe and behind a wall: no direct read, so the
  // share of inquiries that read it is the reflection probability (binomial, 4 sigma). At
  // -12 dB the reflected path no longer closes either: reflections fade with power like direct
  // reads (they used to keep reflection_p at every power).
  world::World room = make_room(10.0, 10.0);
  paint(room, Vec2(1.6, 0.0), Vec2(1.7, 10.1), world::Material::kWall);
  UhfReaderConfig reader = one_antenna_without_fading();
  reader.model.reflection_p = 0.05;
  room.uhf_tags.push_back({TagId{1}, Vec2(0.8, 5.0), 0.0});
  const Pose2 robot(2.8, 5.0, 0.0);
  UhfGeometry g;
  g.distance_m = 2.0;
  g.bearing_rad = kPi;
  EXPECT_LT(detection_probability(reader.model, g, reader.power_dbm, 0.0), 1e-6);
  auto share = [&](double power_dbm) {
    reader.power_dbm = power_dbm;
    UhfReader uhf(reader, room, 1);
    Rng rng(11);
    int hits = 0;
    for (int i = 0; i < kReflectionInquiries; ++i) {
      hits += uhf.inquire(room, robot, 0.25 * i, rng).antennas[0].tags.empty() ? 0 : 1;
    }
    return static_cast<double>(hits) / kReflectionInquiries;
  };
  for (const double power : {30.0, 18.0}) {
    const double p = reflection_probability(reader.model, g, power, 0.0);
    const double sigma = std::sqrt(p * (1.0 - p) / kReflectionInquiries);
    EXPECT_NEAR(share(power), p, 4.0 * sigma + 1e-4) << power;
  }
  EXPECT_NEAR(reflection_probability(reader.model, g, 30.0, 0.0), 0.05, 1e-6);
  EXPECT_LT(reflection_probability(reader.model, g, 18.0, 0.0), 0.005);
}

}  // namespace
}  // namespace rfidslam::sim
