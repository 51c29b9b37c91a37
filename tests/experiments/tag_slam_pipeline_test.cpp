#include "rfidslam/experiments/tag_slam_pipeline.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <unordered_map>

#include "rfidslam/experiments/kleiner.hpp"
#include "rfidslam/experiments/tracking_experiments.hpp"

namespace rfidslam::experiments {
namespace {

// A Kleiner search run at high noise in a 120 m^2 world, simulated once.
const rfidslam::Run& simulated_search_run() {
  static const rfidslam::Run simulated = [] {
    const KleinerScenario scenario{.area_m2 = 120.0,
                                   .noise = sim::OdometryNoiseLevel::kHigh,
                                   .world_seed = 3,
                                   .run_seed = 4,
                                   .covered_share = 0.8,
                                   .max_tour_m = 250.0};
    return simulate_kleiner_run(kleiner_world(scenario), scenario);
  }();
  return simulated;
}

TEST(TagSlamPipeline, CorrectsASimulatedSearchRun) {
  const rfidslam::Run& run = simulated_search_run();
  ASSERT_GE(run.hf_drops.size(), 3u) << "the robot must drop tags";
  TagSlamPipelineConfig config;
  config.tracker.use_scan_matching = false;  // Kleiner's Fig. 3: correction of odometry
  // With its slip detector, as the robot runs (without one, pushing obstacles a quarter of
  // the time adds phantom travel and the EKF is worse than raw odometry: tracking's tests).
  const TagSlamPipelineResult r = run_tag_slam_pipeline(
      {run}, config, &kleiner_slip_models(sim::OdometryNoiseLevel::kHigh).tree);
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

// The demo's tour: out on a search tour and back along it, so the robot passes its tags again
// on the way back and tag SLAM has loops to close (a search tour alone may pass none twice).
TEST(TagSlamPipeline, ATourBackToTheStartPassesItsTagsAgain) {
  KleinerScenario scenario{.area_m2 = 120.0,
                           .noise = sim::OdometryNoiseLevel::kHigh,
                           .world_seed = 3,
                           .run_seed = 4,
                           .covered_share = 0.8,
                           .max_tour_m = 120.0};
  const world::World world = kleiner_world(scenario);
  const rfidslam::Run out = simulate_kleiner_run(world, scenario);
  scenario.return_to_start = true;
  const rfidslam::Run there_and_back = simulate_kleiner_run(world, scenario);
  ASSERT_GE(there_and_back.hf_drops.size(), 3u);
  // Back where it started, and about twice the way.
  const Vec2 start = there_and_back.truth.front().pose.translation();
  EXPECT_LT((there_and_back.truth.back().pose.translation() - start).norm(), 1.0);
  EXPECT_GT(there_and_back.truth.back().t_s, 1.6 * out.truth.back().t_s);
  TagSlamPipelineConfig config;
  config.tracker.use_scan_matching = false;
  config.build_map = false;
  const TagSlamPipelineResult r = run_tag_slam_pipeline(
      {there_and_back}, config, &kleiner_slip_models(sim::OdometryNoiseLevel::kHigh).tree);
  ASSERT_EQ(r.team.group_graphs.size(), 1u);
  // Most tags of the way out are passed again on the way back.
  EXPECT_GE(2 * r.team.group_graphs.front().loop_closures, there_and_back.hf_drops.size());
  const RobotOutcome& robot = r.robots.at(0);
  ASSERT_TRUE(robot.corrected_errors && robot.tracked_errors);
  // Since the slip detector reads the IMU (session 6) this run's tracking is already about as
  // good as its loops make it (tracked 0.202 m, corrected 0.206 m): the correction must not
  // make it worse than that.
  EXPECT_LT(robot.corrected_errors->position_m.mean, robot.tracked_errors->position_m.mean + 0.01);
}

// Laser loops (session 11): the search run revisits places without passing a tag again; its
// scans there, matched against the earlier visit's, close loops the tag graph does not have.
TEST(TagSlamPipeline, LaserLoopsLowerTheErrorOfASearchRun) {
  const rfidslam::Run& run = simulated_search_run();
  TagSlamPipelineConfig config;  // the laser tracker
  config.build_map = false;
  const tracking::SlipModel& slip = kleiner_slip_models(sim::OdometryNoiseLevel::kHigh).tree;
  TagSlamPipelineResult r = track_runs({run}, config, &slip);
  correct_runs({run}, config, r);
  const Trajectory off = r.robots.at(0).corrected;
  const double off_m = r.robots.at(0).corrected_errors->position_m.mean;
  EXPECT_EQ(r.team.group_laser_loops.at(0).candidates, 0u);
  config.slam.laser_loops.enabled = true;
  correct_runs({run}, config, r);
  const tags::LaserLoopSummary& loops = r.team.group_laser_loops.at(0);
  const double on_m = r.robots.at(0).corrected_errors->position_m.mean;
  EXPECT_GT(loops.accepted, 10u) << "candidates " << loops.candidates;
  EXPECT_LT(on_m, off_m - 0.02) << "off " << off_m << " on " << on_m;
  // Off again: the first correction, to the bit.
  config.slam.laser_loops.enabled = false;
  correct_runs({run}, config, r);
  ASSERT_EQ(r.robots.at(0).corrected.size(), off.size());
  for (std::size_t k = 0; k < off.size(); ++k) {
    ASSERT_EQ(r.robots.at(0).corrected[k].pose.vector(), off[k].pose.vector()) << k;
  }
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

// That run with its HF reads filtered by keep(read).
template <typename Keep>
rfidslam::Run search_run_with_reads(Keep keep) {
  rfidslam::Run run = simulated_search_run();
  std::erase_if(run.hf_reads, [&](const HfTagRead& read) { return !keep(read); });
  return run;
}

double largest_position_gap(const Trajectory& a, const Trajectory& b) {
  EXPECT_EQ(a.size(), b.size());
  double gap = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    gap = std::max(gap, (a[i].pose.translation() - b[i].pose.translation()).norm());
  }
  return gap;
}

bool any_note_has(const TagSlamPipelineResult& r, const std::string& text) {
  return std::any_of(r.team.notes.begin(), r.team.notes.end(),
                     [&](const std::string& n) { return n.find(text) != std::string::npos; });
}

TEST(TagSlamPipeline, DegenerateRunsComeBackAsTrackedWithANote) {
  TagSlamPipelineConfig config;
  config.tracker.use_scan_matching = false;
  config.build_map = false;
  const auto check = [&](const rfidslam::Run& run, const std::string& note) {
    const TagSlamPipelineResult r = run_tag_slam_pipeline({run}, config);
    EXPECT_TRUE(any_note_has(r, note)) << "expected a note with '" << note << "'";
    const RobotOutcome& robot = r.robots.at(0);
    EXPECT_LT(largest_position_gap(robot.corrected, robot.tracked), 1e-6) << note;
  };
  check(search_run_with_reads([](const HfTagRead&) { return false; }), "no tag was passed");
  std::optional<TagId> first;
  check(search_run_with_reads([&](const HfTagRead& read) {
          if (!first) first = read.tag;
          return read.tag == *first;
        }),
        "only one tag");
  // Only each tag's first passage (its reads within 2 s of the first): a chain, no loop.
  std::unordered_map<TagId, double> first_read_s;
  const rfidslam::Run chain = search_run_with_reads([&](const HfTagRead& read) {
    const double t0 = first_read_s.emplace(read.tag, read.t_s).first->second;
    return read.t_s < t0 + 2.0;
  });
  check(chain, "no loop");
}

TEST(TagSlamPipeline, OneTrackingCorrectedWithBothVariantsEqualsTwoPipelines) {
  const rfidslam::Run run = search_run_with_reads([](const HfTagRead&) { return true; });
  TagSlamPipelineConfig config;
  config.tracker.use_scan_matching = false;
  config.build_map = false;
  TagSlamPipelineResult reused = track_runs({run}, config);
  correct_runs({run}, config, reused);  // linear first, then the non-linear on the same tracks
  config.slam.variant = tags::Variant::kNonlinear;
  correct_runs({run}, config, reused);
  const TagSlamPipelineResult fresh = run_tag_slam_pipeline({run}, config);
  ASSERT_TRUE(reused.robots.at(0).corrected_errors && fresh.robots.at(0).corrected_errors);
  EXPECT_EQ(largest_position_gap(reused.robots[0].corrected, fresh.robots[0].corrected), 0.0);
  EXPECT_EQ(reused.robots[0].corrected_errors->position_m.mean,
            fresh.robots[0].corrected_errors->position_m.mean);
  EXPECT_THROW(correct_runs({run, run}, config, reused), std::invalid_argument);
}

}  // namespace
}  // namespace rfidslam::experiments
