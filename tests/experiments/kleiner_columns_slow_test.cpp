// The diagnostic columns of kleiner-fig3ab (docs/tags.md, sessions 5-6), checked against the
// run they describe, recomputed another way: the slip detector's recall and precision from the
// tracker's own slip intervals, and the edge-weight oracle against plain least squares.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "rfidslam/experiments/kleiner.hpp"
#include "rfidslam/experiments/registry.hpp"
#include "rfidslam/experiments/tracking_experiments.hpp"
#include "rfidslam/tracking/tracker.hpp"

namespace rfidslam::experiments {
namespace {

constexpr std::uint64_t kSeed = 4;

// One kleiner-fig3ab run of the paper's protocol on 263 m^2, as the sweep runs it.
std::map<std::string, double> fig3ab_values(const std::string& noise, std::uint64_t seed = kSeed) {
  const RunSpec spec{.params = {{"map", "263"}, {"noise", noise}, {"tracker", "odometry"},
                                {"drops", "preset"}, {"tour", "search"}},
                     .seed = seed};
  return find_experiment("kleiner-fig3ab").run(spec);
}

TEST(KleinerFig3abColumns, SlipRecallAndPrecisionAreThoseOfTheTrackersSlipIntervals) {
  const std::map<std::string, double> values = fig3ab_values("bad");
  // The same run (fig3ab: the 263 m^2 building of world seed 1, the run seed as seed), tracked
  // with the same detector; its slip intervals are the increments the detector flagged.
  const sim::OdometryNoiseLevel level = sim::OdometryNoiseLevel::kBad;
  const rfidslam::Run run = simulate_kleiner_run(kleiner_world({.area_m2 = 263.0, .world_seed = 1}),
                                       {.noise = level, .run_seed = kSeed});
  const tracking::TrackResult track = tracking::track(
      run, {.use_scan_matching = false}, &kleiner_slip_models(level).tree);
  ASSERT_FALSE(track.slips.empty());
  std::size_t tp = 0;
  std::size_t fp = 0;
  std::size_t fn = 0;
  std::size_t slip = 0;  // the interval that may hold the current step (steps in time order)
  ASSERT_EQ(run.truth.size(), run.wheel_ticks.size());  // one truth state per tick record
  for (std::size_t i = 1; i < run.wheel_ticks.size(); ++i) {
    const double t0 = run.wheel_ticks[i - 1].t_s;
    const double t1 = run.wheel_ticks[i].t_s;
    while (slip < track.slips.size() && track.slips[slip].t_end_s < t1 - 1e-9) ++slip;
    const bool flagged = slip < track.slips.size() && track.slips[slip].t_begin_s <= t0 + 1e-9;
    ASSERT_DOUBLE_EQ(run.truth[i].t_s, t1);
    const bool truth = run.truth[i].slipping || run.truth[i].stuck;
    tp += flagged && truth ? 1 : 0;
    fp += flagged && !truth ? 1 : 0;
    fn += !flagged && truth ? 1 : 0;
  }
  ASSERT_GT(tp, 0u);
  EXPECT_DOUBLE_EQ(values.at("slip_recall"), static_cast<double>(tp) / static_cast<double>(tp + fn));
  EXPECT_DOUBLE_EQ(values.at("slip_precision"), static_cast<double>(tp) / static_cast<double>(tp + fp));
}

// The oracle gives each edge the covariance C + e e^T of its true error e, so it discounts
// the edges that undetected slip left far outside their covariance. Two bad-noise runs where
// such edges sit on loops (edge NEES > 3): it must beat plain least squares by > 1 cm (with
// the wheel-only detector of session 5 by 1.8 and 2.4 cm; with e = 0 it would equal it, with e
// in the wrong frame it would discount the wrong directions). At clean noise the edges are
// within their covariance and it must be about the same (0.284 / 0.284 m).
TEST(KleinerFig3abColumns, TheEdgeWeightOracleDiscountsTheEdgesThatAreWrong) {
  for (const std::uint64_t seed : {6u, 9u}) {
    const std::map<std::string, double> bad = fig3ab_values("bad", seed);
    ASSERT_GT(bad.at("edge_nees_mean"), 3.0) << "seed " << seed;
    EXPECT_LT(bad.at("oracle_edge_weights_mean_m"), bad.at("corrected_mean_m") - 0.01)
        << "seed " << seed << ": corrected " << bad.at("corrected_mean_m");
  }
  const std::map<std::string, double> clean = fig3ab_values("clean", 1);
  EXPECT_LT(clean.at("edge_nees_mean"), 1.0);
  EXPECT_NEAR(clean.at("oracle_edge_weights_mean_m"), clean.at("corrected_mean_m"), 0.005);
}

// A laser cell tracks the simulation of its odometry twin (same repetition), so the two
// trackers compare paired. On 263 m^2 at bad noise, repetition 2 of the sweep (master seed 1):
// the odometry tracker's corrected error misses 0.25 m (0.311 m, missed slip lengthens the
// edges), scan matching brings it to 0.177 m (docs/tags.md, session 7). Without the pairing the
// laser run would simulate another drive (another odometry error).
// One kleiner-fig3ab repetition of a 263 m^2 cell with each tracker (the same drive: a laser
// cell simulates with its odometry twin's seed), values by tracker.
std::map<std::string, std::map<std::string, double>> both_trackers(const std::string& noise,
                                                                   std::size_t repetition) {
  std::map<std::string, std::map<std::string, double>> by_tracker;
  for (const std::string tracker : {"odometry", "laser"}) {
    const Params cell{{"map", "263"}, {"noise", noise}, {"tracker", tracker},
                      {"drops", "preset"}, {"tour", "search"}};
    const RunSpec spec{.params = cell, .repetition = repetition,
                       .seed = run_seed(1, cell, repetition), .master_seed = 1};
    by_tracker[tracker] = find_experiment("kleiner-fig3ab").run(spec);
  }
  return by_tracker;
}

TEST(KleinerFig3abColumns, TheLaserTrackerCorrectsTheOdometryTwinsDriveBetterAtBadNoise) {
  const auto by_tracker = both_trackers("bad", 2);
  const auto& odometry = by_tracker.at("odometry");
  const auto& laser = by_tracker.at("laser");
  EXPECT_DOUBLE_EQ(laser.at("odometry_mean_m"), odometry.at("odometry_mean_m"));
  EXPECT_GT(odometry.at("corrected_mean_m"), 0.25);
  EXPECT_LT(laser.at("corrected_mean_m"), 0.25);
  EXPECT_LT(laser.at("corrected_mean_m"), odometry.at("corrected_mean_m") - 0.05);
  EXPECT_FALSE(odometry.contains("laser_match_nees"));
  EXPECT_GT(laser.at("laser_matched_share"), 0.5);
  // The laser's own loops (session 11; 263 m^2 bad: lower in 10 of 10 runs) go beside the tag
  // graph's columns, which they leave as they were; the paper's odometry tracker has none.
  EXPECT_FALSE(odometry.contains("corrected_laser_loops_mean_m"));
  EXPECT_GT(laser.at("laser_loops_accepted"), 0.0);
  EXPECT_LE(laser.at("laser_loops_accepted"), laser.at("laser_loops_candidates"));
  EXPECT_LT(laser.at("corrected_laser_loops_mean_m"), laser.at("corrected_mean_m"));
}

// Of the scans the laser tracker's odometry gate rejects at bad noise, those whose stretch since
// the keyframe holds slip the detector missed are the ones where the match was right: on 1240 m^2
// (docs/tags.md, session 10) 96 % of those matches were nearer the true motion than the odometry,
// 2 % of the others. If the missed slip were counted at the wrong states (or the flagged ones),
// the two shares would not part.
TEST(KleinerFig3abColumns, GatedMatchesAreRightWhereTheDetectorMissedSlip) {
  const Params cell{{"map", "263"}, {"noise", "bad"}, {"tracker", "laser"},
                    {"drops", "preset"}, {"tour", "search"}};
  const RunSpec spec{.params = cell, .repetition = 2, .seed = run_seed(1, cell, 2),
                     .master_seed = 1};
  const std::map<std::string, double> laser = find_experiment("kleiner-fig3ab").run(spec);
  const double gated = laser.at("laser_gated_share");
  const double slip = laser.at("laser_gated_missed_slip_share");
  const double slip_better = laser.at("laser_gated_missed_slip_match_better_share");
  const double other_better = laser.at("laser_gated_other_match_better_share");
  ASSERT_GT(gated, 0.0);
  ASSERT_GT(slip, 0.05);
  EXPECT_GT(slip_better, 0.8);
  EXPECT_LT(other_better, 0.2);
  // The overall share is the mix of the two.
  EXPECT_NEAR(laser.at("laser_gated_match_better_share"),
              slip * slip_better + (1.0 - slip) * other_better, 1e-12);
}

// The laser tracker fuses with the robot's own motion noise (motion_noise_of): with the default
// (2.5 cm per keyframe step against encoders ~3 mm off at medium) it trusted the matches over
// the encoders and lost to the odometry tracker on this drive (0.144 m against 0.107 m);
// with the robot's noise it wins (0.060 m). docs/tags.md, session 8.
TEST(KleinerFig3abColumns, TheLaserTrackerWithTheRobotsNoiseBeatsTheOdometryTrackerAtMedium) {
  const auto by_tracker = both_trackers("medium", 4);
  const auto& odometry = by_tracker.at("odometry");
  const auto& laser = by_tracker.at("laser");
  EXPECT_DOUBLE_EQ(laser.at("odometry_mean_m"), odometry.at("odometry_mean_m"));
  EXPECT_LT(laser.at("corrected_mean_m"), odometry.at("corrected_mean_m") - 0.03);
  EXPECT_LT(laser.at("laser_keyframe_fused_error_m"), laser.at("laser_keyframe_odometry_error_m"));
}

}  // namespace
}  // namespace rfidslam::experiments
