#include "rfidslam/experiments/tag_slam_pipeline.hpp"

#include <gtest/gtest.h>

#include "rfidslam/experiments/kleiner.hpp"
#include "rfidslam/experiments/tracking_experiments.hpp"

namespace rfidslam::experiments {
namespace {

TEST(TagSlamPipeline, CorrectsASimulatedSearchRun) {
  const KleinerScenario scenario{.area_m2 = 120.0,
                                 .noise = sim::OdometryNoiseLevel::kHigh,
                                 .world_seed = 3,
                                 .run_seed = 4,
                                 .covered_share = 0.8,
                                 .max_tour_m = 250.0};
  const rfidslam::Run run = simulate_kleiner_run(kleiner_world(scenario), scenario);
  ASSERT_GE(run.hf_drops.size(), 3u) << "the robot must drop tags";
  TagSlamPipelineConfig config;
  config.tracker.use_scan_matching = false;  // Kleiner's Fig. 3: correction of odometry
  // With its slip detector, as the robot runs (without one, pushing obstacles a quarter of
  // the time adds phantom travel and the EKF is worse than raw odometry: tracking's tests).
  const TagSlamPipelineResult r =
      run_tag_slam_pipeline({run}, config, &kleiner_slip_models(scenario.noise).tree);
  const RobotOutcome& robot = r.robots.at(0);
  ASSERT_TRUE(robot.corrected_errors && robot.odometry_errors);
  ASSERT_GE(robot.track.tag_passages.size(), 3u);
  EXPECT_LT(robot.corrected_errors->position_m.mean, robot.odometry_errors->position_m.mean);
  // The correction must not make the tracked trajectory worse.
  EXPECT_LT(robot.corrected_errors->position_m.mean, robot.tracked_errors->position_m.mean + 0.05)
      << "odometry " << robot.odometry_errors->position_m.mean << " tracked "
      << robot.tracked_errors->position_m.mean;
  ASSERT_TRUE(r.map.has_value());
  EXPECT_GT(r.map->scans_inserted, 100u);
}

TEST(TagSlamPipeline, MergesATeamThatStartedApartThroughSharedTags) {
  const KleinerScenario scenario{.area_m2 = 120.0,
                                 .noise = sim::OdometryNoiseLevel::kHigh,
                                 .world_seed = 3,
                                 .run_seed = 7,
                                 .covered_share = 0.8,
                                 .max_tour_m = 500.0};
  const std::vector<rfidslam::Run> runs =
      simulate_kleiner_team(kleiner_world(scenario), scenario, 2);
  ASSERT_EQ(runs.size(), 2u);
  const Vec2 start_gap =
      runs[0].truth.front().pose.translation() - runs[1].truth.front().pose.translation();
  EXPECT_GT(start_gap.norm(), 1.0) << "the robots must start at different places";
  TagSlamPipelineConfig config;
  config.tracker.use_scan_matching = false;
  config.build_map = false;
  const TagSlamPipelineResult r =
      run_tag_slam_pipeline(runs, config, &kleiner_slip_models(scenario.noise).tree);
  ASSERT_EQ(r.team.groups.size(), 1u) << "the robots share tags, so one map";
  ASSERT_TRUE(r.tag_errors_after.has_value());
  // The merged tag map (one alignment for both robots' tags) is as good as a robot's own.
  EXPECT_LT(r.tag_errors_after->position_m.mean, 0.5);
  for (const RobotOutcome& robot : r.robots) {
    ASSERT_TRUE(robot.corrected_errors.has_value());
    EXPECT_LT(robot.corrected_errors->position_m.mean, robot.odometry_errors->position_m.mean);
  }
}

}  // namespace
}  // namespace rfidslam::experiments
