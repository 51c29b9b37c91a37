// Table builders of the Vorst experiments, against hand-computed statistics over tours.
#include "rfidslam/experiments/vorst.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "rfidslam/core/angle.hpp"
#include "rfidslam/experiments/fingerprint_outputs.hpp"
#include "rfidslam/experiments/vorst_experiments.hpp"
#include "rfidslam/sim/robot_config.hpp"
#include "rfidslam/sim/scenario.hpp"
#include "rfidslam/world/generator.hpp"

namespace rfidslam::experiments {
namespace {

// Largest |yaw error| of an odometry stream against the truth (both start at the true pose).
double max_heading_error_deg(const std::vector<StampedPose>& odometry, const Run& run) {
  double worst = 0.0;
  std::size_t k = 0;
  for (const TruthState& t : run.truth) {
    while (k + 1 < odometry.size() && odometry[k + 1].t_s <= t.t_s) ++k;
    worst = std::max(worst, std::abs(wrap_angle(odometry[k].pose.yaw() - t.pose.yaw())));
  }
  return rad_to_deg(worst);
}

TEST(FingerprintOutcome, DefaultRobotTurnsByItsImuThroughSlip) {
  // Regression: `rfidslam simulate --generate 150 --seed 3` then `slam fingerprints` gave
  // 1.02 m with heading errors up to 174 deg. All 23 loop closures were right (< 0.4 m); the
  // wheel odometry turned ~90 deg on a slip patch (t = 56-61 s) while the body drove straight,
  // and the graph's odometry edges held that turn. The pipeline now reads the default robot's
  // IMU heading (with_imu_heading). Same world, robot and seed as the command.
  world::FloorPlanConfig plan;
  plan.free_area_m2 = 150.0;
  plan.seed = 1;
  const world::World world = world::generate_floor_plan(plan);
  const sim::RobotConfig robot = sim::robot_preset("default");
  sim::ScenarioConfig scenario;
  scenario.seed = 3;
  const std::vector<rfidslam::Run> runs = sim::simulate_scenario(world, robot, scenario);
  ASSERT_EQ(runs.size(), 1U);
  const rfidslam::Run& run = runs.front();
  ASSERT_FALSE(run.odometry.empty());
  EXPECT_GT(max_heading_error_deg(run.odometry, run), 60.0);  // the scenario still slips
  const rfidslam::Run fused = with_imu_heading(run);
  EXPECT_LT(max_heading_error_deg(fused.odometry, run), 10.0);
  EXPECT_EQ(fused.uhf_inquiries.size(), run.uhf_inquiries.size());
  // End to end as `slam fingerprints` runs it (was 1.02 m mean, 174 deg).
  const FingerprintOutcome o = run_fingerprint_outcome(run, fingerprints::FingerprintConfig{});
  ASSERT_TRUE(o.metrics.has_value());
  EXPECT_TRUE(o.imu_heading);
  EXPECT_LT(o.metrics->estimate_heading_deg.max, 20.0);
  EXPECT_LT(o.metrics->estimate_m.mean, 0.5);
  EXPECT_EQ(o.metrics->false_loops, 0U);
  // A run without an IMU (the Vorst robot, the paper's) is read as logged.
  rfidslam::Run no_imu = run;
  no_imu.imu.clear();
  EXPECT_EQ(with_imu_heading(no_imu).odometry.size(), run.odometry.size());
}

TEST(VorstTables, TableOneAggregatesTourMeansByHand) {
  const std::vector<std::map<std::string, double>> tours = {
      {{"p0.80_mean_m", 0.2}, {"odometry_mean_m", 1.0}},
      {{"p0.80_mean_m", 0.4}, {"odometry_mean_m", 2.0}}};
  EXPECT_EQ(threshold_key(0.8, "mean_m"), "p0.80_mean_m");
  const std::string t = vorst_table1(tours, {0.8});
  // mean 0.3, population std 0.1, median 0.3, max 0.4; the paper's row beside it.
  EXPECT_NE(t.find("| 0.8 | 0.300 +- 0.100 | 0.300 | 0.400 | 0.397 +- 0.105 | 0.412 | 0.568 |"),
            std::string::npos) << t;
  EXPECT_NE(t.find("| odometry | 1.500 +- 0.500 | 1.500 | 2.000 |"), std::string::npos) << t;
}

TEST(VorstTables, TableThreeShowsPowerRowsAndTags) {
  const std::map<double, std::vector<std::map<std::string, double>>> by_power = {
      {0.0, {{{"p0.80_mean_m", 0.5}, {"tags_per_inquiry", 10.0}, {"p0.80_loops", 4.0},
              {"p0.80_loop_error_m", 0.2}, {"read_distance_median_m", 1.5},
              {"read_distance_p90_m", 4.0}, {"p0.80_candidate_precision", 0.9},
              {"p0.80_revisit_recall", 0.8}, {"p1_true_distance_m", 0.15}}}},
      {12.0, {{{"p0.80_mean_m", 0.25}, {"tags_per_inquiry", 3.0}, {"p0.80_loops", 0.0},
               {"p0.80_loop_error_m", 0.0}, {"read_distance_median_m", 1.0},
               {"read_distance_p90_m", 2.0}, {"p0.80_candidate_precision", 1.0},
               {"p0.80_revisit_recall", 0.2}, {"p1_true_distance_m", 0.1}},
              {{"p0.80_mean_m", 0.25}, {"tags_per_inquiry", 3.0}, {"p0.80_loops", 2.0},
               {"p0.80_loop_error_m", 0.1}, {"read_distance_median_m", 1.2},
               {"read_distance_p90_m", 3.0}, {"p0.80_candidate_precision", 0.8},
               {"p0.80_revisit_recall", 0.4}, {"p1_true_distance_m", 0.2}}}}};
  const std::string t = vorst_table3(by_power, 0.8);
  EXPECT_NE(t.find("| full | 0.500 +- 0.000 | 0.500 | 0.500 | 10.0 | 1.50 / 4.00 | 4.0 | 0.200 | "
                   "0.900 | 0.800 | 0.150 | 0.446 +- 0.091"),
            std::string::npos) << t;
  // Constraints per tour over both tours; their error only over the tour that has some.
  EXPECT_NE(t.find("| -12 dB | 0.250 +- 0.000 | 0.250 | 0.250 | 3.0 | 1.10 / 2.50 | 1.0 | 0.100 | "
                   "0.900 | 0.300 | 0.150 | 0.259 +- 0.115"),
            std::string::npos) << t;
}

TEST(VorstTables, TableTwoShowsKernelWeightsOfTrueAndFalseLoops) {
  // Weights of false loops are averaged over the tours that have false loops only; the lowest
  // true and highest false weight are over all tours; pruned loops are per tour.
  const std::vector<std::map<std::string, double>> tours = {
      {{"p0.80_loops", 4.0}, {"p0.80_false_loops", 1.0}, {"p0.80_loop_weight_true", 0.9},
       {"p0.80_loop_weight_false", 0.2}, {"p0.80_effective_false_loops", 0.0},
       {"p0.80_loop_weight_true_min", 0.85}, {"p0.80_loop_weight_false_max", 0.2},
       {"p0.80_pruned_loops", 2.0}, {"p0.80_pruned_false_loops", 1.0}},
      {{"p0.80_loops", 2.0}, {"p0.80_false_loops", 0.0}, {"p0.80_loop_weight_true", 0.7},
       {"p0.80_loop_weight_false", 0.0}, {"p0.80_effective_false_loops", 0.0},
       {"p0.80_loop_weight_true_min", 0.6}, {"p0.80_loop_weight_false_max", 0.0},
       {"p0.80_pruned_loops", 1.0}, {"p0.80_pruned_false_loops", 1.0}}};
  const std::string t = vorst_table2(tours, {0.8});
  EXPECT_NE(t.find("| 1.50 (1.00) | 0.80 / 0.20 | 0.600 / 0.200 | 0.00 |"), std::string::npos) << t;
}

TEST(VorstTables, WanderTableAveragesDiagnosticsOverToursThatHaveThem) {
  // Tour b has no candidate, no true revisit, no p = 1 pair and no near revisit: it counts in
  // the error, the constraints and the tags, not in precision, recall, p = 1 distance, offset.
  const std::map<std::string, double> a = {{"p0.80_mean_m", 0.2},
                                           {"p0.80_false_loops", 1.0},
                                           {"p0.80_loops", 4.0},
                                           {"p0.80_loop_error_m", 0.3},
                                           {"p0.80_loop_error_along_m", 0.1},
                                           {"p0.80_loop_error_lateral_m", 0.25},
                                           {"p0.80_candidates", 5.0},
                                           {"p0.80_candidate_precision", 0.8},
                                           {"true_revisits", 10.0},
                                           {"p0.80_revisit_recall", 0.6},
                                           {"p1_true_distance_m", 0.2},
                                           {"tags_per_inquiry", 10.0},
                                           {"odometry_mean_m", 1.0},
                                           {"near_revisits", 50.0},
                                           {"revisit_offset_rms_m", 0.25},
                                           {"revisit_offset_median_m", 0.1}};
  std::map<std::string, double> b = a;
  for (const char* key :
       {"p0.80_false_loops", "p0.80_loops", "p0.80_loop_error_m", "p0.80_candidates",
        "p0.80_candidate_precision", "true_revisits", "p0.80_revisit_recall", "p1_true_distance_m",
        "near_revisits", "revisit_offset_rms_m", "revisit_offset_median_m"}) {
    b[key] = 0.0;
  }
  b["p0.80_mean_m"] = 0.4;
  b["tags_per_inquiry"] = 6.0;
  b["odometry_mean_m"] = 2.0;
  VorstWanderRuns runs;
  runs.by_power = {{0.0, {a, b}}, {12.0, {a}}};
  runs.full_power = {a, b, a};
  const std::string t = vorst_wander_table({{0.2, runs}}, 0.8);
  EXPECT_NE(t.find("| 0.20 | full | 0.300 +- 0.100 | 0.300 | 0.400 | 0.50 | 2.0 | 0.300 | 0.100 / "
                   "0.250 | 0.800 | "
                   "0.600 | 0.200 | 8.0 | 1.500 | 0.250 / 0.100 |"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("| 0.20 | -12 dB | 0.200 +- 0.000 |"), std::string::npos) << t;
  // Table I row: 3 tours, mean 0.8 / 3, false loops summed (2), odometry 4 / 3.
  EXPECT_NE(t.find("| 0.20 | 0.267 +- 0.094 | 0.200 | 0.400 | 2 | 2.7 | 0.300 | 0.100 / 0.250 | "
                   "1.333 +- 0.471 | "
                   "0.250 / 0.100 | 3 |"),
            std::string::npos)
      << t;
}

TEST(VorstTables, WanderSweepPairsEveryPowerCellWithEverySigma) {
  // Per sigma: 13 tours at full power and tours 0-6 at -4, -8, -12 dB (34 cells), 5 sigmas.
  std::map<std::string, std::map<std::string, int>> count;
  for (const auto& p : vorst_wander_experiment().cells()) ++count[p.at("wander")][p.at("power_db")];
  ASSERT_EQ(count.size(), 5U);
  for (const auto& [sigma, powers] : count) {
    EXPECT_EQ(powers.at("0"), 13) << sigma;
    for (const char* reduced : {"4", "8", "12"}) EXPECT_EQ(powers.at(reduced), 7) << sigma;
  }
  EXPECT_TRUE(count.count("0"));  // the planned tours, as vorst-table1/-table3 run them
}

TEST(VorstTour, DiagnosticsAgainstTruthOnAShortTour) {
  // Tour 1 (84 m) at full power and -12 dB, theta_p 0.8 only: the reads are nearer at lower
  // power, the classifier's candidates lie in the label region in truth and find part of the
  // true revisits; a pair with 16 of 16 votes lies well inside the 0.5 m label.
  VorstTourSpec spec;
  spec.tour = 1;
  spec.thresholds = {0.8};
  const std::map<std::string, double> full = run_vorst_tour(spec);
  spec.power_reduction_db = 12.0;
  const std::map<std::string, double> low = run_vorst_tour(spec);
  for (const auto* v : {&full, &low}) {
    EXPECT_GT(v->at("read_distance_median_m"), 0.3);
    EXPECT_LT(v->at("read_distance_median_m"), v->at("read_distance_p90_m"));
    EXPECT_GT(v->at("true_revisits"), 10.0);
    EXPECT_GT(v->at("p0.80_candidate_precision"), 0.8);
    EXPECT_GT(v->at("p0.80_revisit_recall"), 0.0);
    EXPECT_LE(v->at("p0.80_revisit_recall"), 1.0);
    EXPECT_LT(v->at("p1_true_distance_m"), 0.4);
    // No kernel: every kept loop edge has weight 1.
    if (v->at("p0.80_loops") > v->at("p0.80_false_loops")) {
      EXPECT_DOUBLE_EQ(v->at("p0.80_loop_weight_true"), 1.0);
    }
  }
  EXPECT_LT(low.at("read_distance_median_m"), full.at("read_distance_median_m"));
  EXPECT_LT(low.at("tags_per_inquiry"), full.at("tags_per_inquiry"));
  // Revisits of the planned tour: same place and heading again (offset within 1 m, in truth).
  EXPECT_GT(full.at("near_revisits"), 50.0);
  EXPECT_GT(full.at("revisit_offset_rms_m"), 0.0);
  EXPECT_LT(full.at("revisit_offset_rms_m"), 1.0);
  EXPECT_LE(full.at("revisit_offset_median_m"), full.at("revisit_offset_rms_m"));
  // The constraints' error splits into parts along and across the path, each at most the whole.
  EXPECT_GT(full.at("p0.80_loop_error_along_m"), 0.0);
  EXPECT_LE(full.at("p0.80_loop_error_along_m"), full.at("p0.80_loop_error_m") + 1e-12);
  EXPECT_LE(full.at("p0.80_loop_error_lateral_m"), full.at("p0.80_loop_error_m") + 1e-12);
  // With the tours' lateral wander the revisits lie farther apart (same odometry seed).
  spec.power_reduction_db = 0.0;
  spec.wander.sigma_m = 0.3;
  const std::map<std::string, double> wandering = run_vorst_tour(spec);
  EXPECT_GT(wandering.at("revisit_offset_median_m"), full.at("revisit_offset_median_m") + 0.05);
}

}  // namespace
}  // namespace rfidslam::experiments
