// Tours: length, clearance, coverage; the 13 Vorst tours; the Vorst preset's odometry error.
#include "rfidslam/sim/tour.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/sim/odometry_error.hpp"
#include "rfidslam/sim/simulation.hpp"
#include "rfidslam/world/generator.hpp"
#include "rfidslam/world/queries.hpp"
#include "test_worlds.hpp"

namespace rfidslam::sim {
namespace {

const world::World& vorst_world() {
  static const world::World w = world::generate_floor_plan(vorst_floor_plan(2010));
  return w;
}

const std::vector<Tour>& vorst_tour_set() {
  static const std::vector<Tour> tours = vorst_tours(vorst_world(), 100);
  return tours;
}

// Distinct tags per inquiry (all antennas together): mean and max.
std::pair<double, std::size_t> tags_per_inquiry(const rfidslam::Run& run) {
  double sum = 0.0;
  std::size_t most = 0;
  for (const UhfInquiry& q : run.uhf_inquiries) {
    std::set<std::uint64_t> ids;
    for (const UhfAntennaReads& a : q.antennas) {
      for (const UhfTagCount& t : a.tags) ids.insert(t.tag.value);
    }
    sum += static_cast<double>(ids.size());
    most = std::max(most, ids.size());
  }
  return {sum / static_cast<double>(run.uhf_inquiries.size()), most};
}

TEST(TourPlanner, RandomTourHasRequestedLengthAndClearance) {
  const world::World& w = vorst_world();
  const TourPlanner planner(w, PlannerConfig{});
  const GridMap<float> clearance = world::obstacle_distance(w);
  Rng rng(4);
  TourConfig config;
  config.length_m = 120.0;
  const Tour tour = planner.random_tour(config, rng);
  EXPECT_NEAR(tour.length_m, 120.0, 0.5);
  EXPECT_NEAR(path_length_m(tour.start.translation(), tour.waypoints), tour.length_m, 1e-9);
  Vec2 prev = tour.start.translation();
  for (const Vec2& p : tour.waypoints) {
    EXPECT_GE(clearance.at(clearance.limits().cell_of(p)), 0.39);
    EXPECT_LT((p - prev).norm(), 0.5);  // dense, connected
    prev = p;
  }
}

TEST(TourPlanner, CoverageTourCoversTheFreeSpace) {
  world::World room = testing::make_room(12.0, 8.0);
  testing::paint(room, Vec2(6.0, 0.0), Vec2(6.2, 6.0), world::Material::kWall);
  const TourPlanner planner(room, PlannerConfig{});
  CoverageConfig config;
  const Tour tour = planner.coverage_tour(config, Vec2(1.0, 1.0));
  std::size_t covered = 0;
  for (const Vec2& p : planner.reachable_points()) {
    double best = 1e9;
    for (const Vec2& w : tour.waypoints) best = std::min(best, (w - p).norm());
    covered += best <= config.sensor_radius_m + 0.3 ? 1 : 0;
  }
  EXPECT_GE(static_cast<double>(covered),
            0.95 * static_cast<double>(planner.reachable_points().size()));
  EXPECT_GT(tour.length_m, 10.0);
}

TEST(TourPlanner, VorstToursSpanPaperLengths) {
  const std::vector<Tour>& tours = vorst_tour_set();
  ASSERT_EQ(tours.size(), 13U);
  EXPECT_NEAR(tours.front().length_m, 68.0, 0.5);
  EXPECT_NEAR(tours.back().length_m, 295.0, 0.5);
}

TEST(VorstScenario, WorldHasAbout400Tags) {
  const world::World& w = vorst_world();
  EXPECT_GT(w.uhf_tags.size(), 350U);
  EXPECT_LT(w.uhf_tags.size(), 450U);
}

TEST(VorstScenario, OdometryResidualMatchesPaper) {
  // Vorst 2010: odometry alone leaves 1.27 +- 0.65 m mean residual after rigid alignment over
  // 13 tours. The preset was calibrated on 104 tours (8 tour sets, `sim_bench
  // --vorst-odometry=8`) to 1.274 +- 0.676 m, set means 1.03-1.56 and spreads 0.44-0.92; this
  // set (1.38 +- 0.92: one tour pushes a shelf corner for 3.5 s) must land near the paper's.
  RobotConfig robot = robot_preset("vorst");
  robot.laser.enabled = false;
  robot.uhf.enabled = false;
  const std::vector<Tour>& tours = vorst_tour_set();
  std::vector<double> errors;
  for (std::size_t i = 0; i < tours.size(); ++i) {
    SimulationConfig config;
    config.seed = i;
    const rfidslam::Run run =
        simulate_robot(vorst_world(), robot, tours[i].start, tours[i].waypoints, config);
    errors.push_back(aligned_mean_error(truth_poses(run), run.odometry));
  }
  double mean = 0.0;
  for (const double e : errors) mean += e / static_cast<double>(errors.size());
  double variance = 0.0;
  for (const double e : errors) {
    variance += (e - mean) * (e - mean) / static_cast<double>(errors.size() - 1);
  }
  EXPECT_GT(mean, 0.9);
  EXPECT_LT(mean, 1.6);
  EXPECT_GT(std::sqrt(variance), 0.3);
  EXPECT_LT(std::sqrt(variance), 1.2);
}

TEST(VorstScenario, TagsPerInquiryFallWithPower) {
  // Paper: 11.5 tags per inquiry at full power (at most 37), 3.2 at -12 dB. Measured over all
  // 13 tours: 11.2 (max 29) and 2.95 (docs/simulation.md); here the shortest tour.
  RobotConfig robot = robot_preset("vorst");
  robot.laser.enabled = false;
  const Tour& tour = vorst_tour_set().front();
  const auto [full, most] = tags_per_inquiry(
      simulate_robot(vorst_world(), robot, tour.start, tour.waypoints, SimulationConfig{}));
  robot.uhf.power_dbm -= 12.0;
  const auto [low, low_most] = tags_per_inquiry(
      simulate_robot(vorst_world(), robot, tour.start, tour.waypoints, SimulationConfig{}));
  EXPECT_GT(full, 7.0);
  EXPECT_LT(full, 16.0);
  EXPECT_GT(low, 1.5);
  EXPECT_LT(low, 5.0);
  EXPECT_GT(most, 15U);
  EXPECT_LT(low_most, most);
}

// A straight tour along the centre line (y = 2.05) of a 100 m x 4 m hall, a waypoint every 0.2 m.
Tour straight_tour() {
  Tour t;
  t.start = Pose2(Vec2(1.0, 2.05), 0.0);
  for (int k = 1; k <= 490; ++k) t.waypoints.emplace_back(1.0 + 0.2 * k, 2.05);
  t.length_m = path_length_m(t.start.translation(), t.waypoints);
  return t;
}

TEST(TourWander, OffIsThePlannedTourAndDrawsNothing) {
  const world::World hall = testing::make_room(100.0, 4.0);
  const TourPlanner planner(hall, PlannerConfig{});
  const Tour planned = straight_tour();
  Rng rng(7);
  const Rng before = rng;
  const Tour same = planner.wander(planned, WanderConfig{}, rng);
  EXPECT_EQ(same.waypoints, planned.waypoints);
  EXPECT_EQ(same.start.translation(), planned.start.translation());
  EXPECT_EQ(same.start.yaw(), planned.start.yaw());
  EXPECT_TRUE(rng == before);
  // The Vorst tours with the wander off are the planned ones, bit for bit.
  const std::vector<Tour> off = vorst_tours(vorst_world(), 100, {}, WanderConfig{});
  ASSERT_EQ(off.size(), vorst_tour_set().size());
  for (std::size_t i = 0; i < off.size(); ++i) {
    EXPECT_EQ(off[i].waypoints, vorst_tour_set()[i].waypoints) << i;
    EXPECT_EQ(off[i].start.translation(), vorst_tour_set()[i].start.translation()) << i;
  }
}

TEST(TourWander, LateralOffsetHasTheConfiguredSpreadAndCorrelation) {
  // Unclipped in the 4 m hall (drivable band +-1.6 m): the offset is the process itself,
  // stationary N(0, sigma^2), correlation (1 + 2) exp(-2) = 0.41 at 15 waypoints (3 m) lag
  // with l = 1.5 m, and smooth: slope rms sigma / l = 0.133.
  const world::World hall = testing::make_room(100.0, 4.0);
  const TourPlanner planner(hall, PlannerConfig{});
  const Tour planned = straight_tour();
  WanderConfig config;
  config.sigma_m = 0.2;
  config.correlation_m = 1.5;
  double sum = 0.0, sum2 = 0.0, lag = 0.0, n = 0.0, n_lag = 0.0, slope2 = 0.0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    Rng rng(seed);
    const Tour t = planner.wander(planned, config, rng);
    ASSERT_EQ(t.waypoints.size(), planned.waypoints.size());
    std::vector<double> y;
    for (std::size_t k = 0; k < t.waypoints.size(); ++k) {
      EXPECT_NEAR(t.waypoints[k].x(), planned.waypoints[k].x(), 1e-9);  // along the normal only
      y.push_back(t.waypoints[k].y() - 2.05);
    }
    for (std::size_t k = 0; k < y.size(); ++k) {
      sum += y[k];
      sum2 += y[k] * y[k];
      n += 1.0;
      if (k + 15 < y.size()) {
        lag += y[k] * y[k + 15];
        n_lag += 1.0;
      }
      if (k > 0) slope2 += std::pow((y[k] - y[k - 1]) / 0.2, 2);
    }
    // Paired: the same draws at twice the sigma give twice the offset (nothing clipped here).
    WanderConfig twice = config;
    twice.sigma_m = 0.4;
    Rng again(seed);
    const Tour t2 = planner.wander(planned, twice, again);
    for (std::size_t k = 0; k < y.size(); ++k) {
      EXPECT_NEAR(t2.waypoints[k].y() - 2.05, 2.0 * y[k], 1e-9);
    }
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_LT(std::abs(mean), 0.05);
  EXPECT_GT(sd, 0.17);
  EXPECT_LT(sd, 0.23);
  const double rho = lag / n_lag / (sd * sd);
  EXPECT_GT(rho, 0.28);
  EXPECT_LT(rho, 0.53);
  const double slope_rms = std::sqrt(slope2 / (n - 8.0));
  EXPECT_GT(slope_rms, 0.10);
  EXPECT_LT(slope_rms, 0.17);
}

TEST(TourWander, NarrowAisleClipsTheOffsetToTheClearance) {
  // 1.3 m aisle, clearance 0.4 m: drivable only within ~0.25 m of the centre line (y = 0.7).
  const world::World aisle = testing::make_room(100.0, 1.3);
  const TourPlanner planner(aisle, PlannerConfig{});
  Tour planned;
  planned.start = Pose2(Vec2(1.0, 0.7), 0.0);
  for (int k = 1; k <= 490; ++k) planned.waypoints.emplace_back(1.0 + 0.2 * k, 0.7);
  WanderConfig config;
  config.sigma_m = 0.3;
  Rng rng(3);
  const Tour t = planner.wander(planned, config, rng);
  double largest = 0.0;
  for (const Vec2& p : t.waypoints) {
    EXPECT_TRUE(planner.drivable(p));
    largest = std::max(largest, std::abs(p.y() - 0.7));
  }
  EXPECT_GT(largest, 0.15);  // it does wander
  EXPECT_LT(largest, 0.33);  // but no further than the clearance lets it
}

TEST(TourWander, VorstToursStayDrivableAndAreReproducible) {
  WanderConfig config;
  config.sigma_m = 0.3;
  const std::vector<Tour> a = vorst_tours(vorst_world(), 100, {}, config);
  const std::vector<Tour> b = vorst_tours(vorst_world(), 100, {}, config);
  const TourPlanner planner(vorst_world(), PlannerConfig{});
  ASSERT_EQ(a.size(), 13U);
  double moved = 0.0;
  std::size_t points = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].waypoints, b[i].waypoints) << i;  // same seed, same tour
    ASSERT_EQ(a[i].waypoints.size(), vorst_tour_set()[i].waypoints.size());
    EXPECT_TRUE(planner.drivable(a[i].start.translation()));
    Vec2 prev = a[i].start.translation();
    for (std::size_t k = 0; k < a[i].waypoints.size(); ++k) {
      const Vec2& p = a[i].waypoints[k];
      // Every point of every segment keeps the clearance (checked at a quarter cell).
      for (int s = 1; s <= 40; ++s) {
        ASSERT_TRUE(planner.drivable(prev + (s / 40.0) * (p - prev))) << i << " " << k;
      }
      EXPECT_LT((p - prev).norm(), 1.5);
      moved += (p - vorst_tour_set()[i].waypoints[k]).squaredNorm();
      ++points;
      prev = p;
    }
  }
  // rms offset from the planned path: below sigma (the clearance clips), well above zero.
  EXPECT_GT(std::sqrt(moved / double(points)), 0.15);
  EXPECT_LT(std::sqrt(moved / double(points)), 0.3);
  const std::vector<Tour> other = vorst_tours(vorst_world(), 101, {}, config);
  EXPECT_NE(other[3].waypoints, a[3].waypoints);
}

TEST(TourPlanner, RejectsBadConfig) {
  TourConfig c;
  c.length_m = -1.0;
  EXPECT_THROW(c.validate(), ConfigError);
  PlannerConfig p;
  p.clearance_m = 0.0;
  EXPECT_THROW(TourPlanner(testing::make_room(3, 3), p), ConfigError);
  WanderConfig w;
  w.sigma_m = -0.1;
  EXPECT_THROW(w.validate(), ConfigError);
  w.sigma_m = 0.2;
  w.correlation_m = 0.0;
  EXPECT_THROW(w.validate(), ConfigError);
  EXPECT_THROW(vorst_tours(vorst_world(), 100, {}, w), ConfigError);
}

}  // namespace
}  // namespace rfidslam::sim
