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

TEST(TourPlanner, RejectsBadConfig) {
  TourConfig c;
  c.length_m = -1.0;
  EXPECT_THROW(c.validate(), ConfigError);
  PlannerConfig p;
  p.clearance_m = 0.0;
  EXPECT_THROW(TourPlanner(testing::make_room(3, 3), p), ConfigError);
}

}  // namespace
}  // namespace rfidslam::sim
