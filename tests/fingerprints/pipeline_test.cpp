// End-to-end scenarios on fixed-seed synthetic warehouse runs: the pipeline finds true loop
// closures and beats odometry clearly; online mode ends where batch does; the self-supervised
// labels agree with ground truth; degenerate runs give clear errors or empty results.
#include "rfidslam/fingerprints/pipeline.hpp"

#include <algorithm>
#include <optional>

#include <gtest/gtest.h>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/eval/ate.hpp"
#include "rfidslam/fingerprints/online.hpp"
#include "rfidslam/fingerprints/synthetic.hpp"
#include "rfidslam/graph/edge_errors.hpp"
#include "rfidslam/graph/robust_kernel.hpp"

namespace rfidslam::fingerprints {
namespace {

using RunData = rfidslam::Run;

const RunData& scenario_run() {
  static const RunData run = synthetic_uhf_run(SyntheticConfig{.seed = 5, .inquiries = 500});
  return run;
}

const FingerprintConfig kIndexed{.search = CandidateSearch::kInvertedIndex};

double mean_ate(const std::vector<Pose2>& est, const RunData& run) {
  std::vector<eval::PosePair> pairs;
  for (std::size_t k = 0; k < est.size(); ++k) {
    pairs.push_back({run.truth[k].t_s, est[k], run.truth[k].pose});
  }
  return eval::absolute_trajectory_error(pairs).position_m.mean;
}

TEST(FingerprintSlam, BeatsOdometryWithTrueLoopClosuresOnAFixedSeedRun) {
  const RunData& run = scenario_run();
  const FingerprintSlamResult r = run_fingerprint_slam(run, kIndexed);
  ASSERT_GE(r.loop_closures.size(), 3u);
  for (const LoopClosure& loop : r.loop_closures) {  // every inferred constraint is true
    const double gap = (run.truth[loop.candidate.i].pose.translation() -
                        run.truth[loop.candidate.j].pose.translation()).norm();
    EXPECT_LT(gap, 1.0) << loop.candidate.i << " - " << loop.candidate.j;
  }
  const double odo = mean_ate(r.odometry, run);
  const double est = mean_ate(r.estimate, run);
  EXPECT_GT(odo, 0.4);  // the scenario really needs correcting
  EXPECT_LT(est, 0.6 * odo) << "odometry " << odo << " m";  // measured: 0.325 vs 0.618
  EXPECT_LT(est, 0.4);
}

TEST(FingerprintSlam, SelfSupervisedLabelsAgreeWithGroundTruth) {
  const RunData& run = scenario_run();
  const PreparedRun p = prepare_run(run, kIndexed);
  const TrainingSet& t = p.model.training;
  ASSERT_GT(t.size(), 1000u);
  std::size_t agree = 0;
  std::size_t positives = 0;
  for (std::size_t r = 0; r < t.size(); ++r) {
    const bool truth = is_positive_pair(run.truth[t.first[r]].pose, run.truth[t.second[r]].pose,
                                        kIndexed);
    agree += truth == bool(t.positive[r]);
    positives += t.positive[r];
  }
  EXPECT_GT(positives, 50u);
  EXPECT_GT(double(agree) / double(t.size()), 0.97);
}

/// A certain (p = 1) candidate between two places > 5 m apart in truth, at an i with no other
/// candidate within 2 m of travel (so screening keeps it) and >= 20 m of travel after j.
std::optional<LoopCandidate> false_closure(const PreparedRun& p, const RunData& run) {
  const auto travel = [&](std::size_t k) { return p.combined[k].odometry.travel_m; };
  const auto truth_gap = [&](std::size_t a, std::size_t b) {
    return (run.truth[a].pose.translation() - run.truth[b].pose.translation()).norm();
  };
  std::optional<LoopCandidate> planted;
  for (std::size_t i = p.combined.size() - 1; i > 0 && !planted; --i) {
    const bool alone = std::none_of(p.lc_positive.begin(), p.lc_positive.end(), [&](const auto& c) {
      return std::abs(travel(c.i) - travel(i)) < 2.0;
    });
    for (std::size_t j = 0; alone && j < i && travel(i) - travel(j) >= 20.0; ++j) {
      if (truth_gap(i, j) > 5.0) {
        planted = LoopCandidate{i, j, 1.0};
        break;
      }
    }
  }
  return planted;
}

/// The scenario prepared under a config, with false_closure planted among its candidates, and
/// the clean run's error.
struct PlantedRun {
  PreparedRun prepared;
  double clean_error = 0.0;
};

/// Plants false_closure and expects config's consistency check to drop exactly it, the result
/// then the clean run's.
PlantedRun expect_planted_closure_rejected(const FingerprintConfig& config) {
  const RunData& run = scenario_run();
  PlantedRun out{.prepared = prepare_run(run, config)};
  out.clean_error = mean_ate(estimate(out.prepared, config).estimate, run);
  const std::optional<LoopCandidate> planted = false_closure(out.prepared, run);
  EXPECT_TRUE(planted);
  if (!planted) return out;
  out.prepared.lc_positive.push_back(*planted);
  const FingerprintSlamResult checked = estimate(out.prepared, config);
  EXPECT_EQ(checked.rejected_loop_closures.size(), 1u);
  if (!checked.rejected_loop_closures.empty()) {
    EXPECT_EQ(checked.rejected_loop_closures[0].candidate, *planted);
  }
  EXPECT_NEAR(mean_ate(checked.estimate, run), out.clean_error, 1e-9);
  return out;
}

TEST(FingerprintSlam, ConsistencyCheckDropsAPlantedFalseLoopClosure) {
  const PlantedRun planted = expect_planted_closure_rejected(kIndexed);
  FingerprintConfig unchecked = kIndexed;
  unchecked.loop_max_chi2 = 0.0;  // the paper: every screened candidate is an edge
  const FingerprintSlamResult kept = estimate(planted.prepared, unchecked);
  EXPECT_TRUE(kept.rejected_loop_closures.empty());
  EXPECT_GT(mean_ate(kept.estimate, scenario_run()), planted.clean_error + 0.1);
}

TEST(FingerprintSlam, RobustKernelStartsFromTheLeastSquaresSolution) {
  // Strong heading drift (odometry 2.46 m): from the odometry every loop edge looks like an
  // outlier to DCS, which held the graph at the odometry and let the chi2 check drop all 5 true
  // loops (measured: 2.46 m; the map world's tour 5 lost 12 of 14). Started at the
  // least-squares solution, DCS keeps them and ends where least squares does (1.36 m).
  const RunData run = synthetic_uhf_run(
      SyntheticConfig{.seed = 5, .inquiries = 500, .odometry_yaw_drift_rad_per_m = 0.02});
  const PreparedRun p = prepare_run(run, kIndexed);
  const FingerprintSlamResult plain = estimate(p, kIndexed);
  FingerprintConfig dcs = kIndexed;
  dcs.optimizer.robust = {
      .type = graph::RobustKernelType::kDcs, .delta = 1.0, .odometry_exempt = true};
  const FingerprintSlamResult robust = estimate(p, dcs);
  ASSERT_GE(plain.loop_closures.size(), 3u);
  EXPECT_TRUE(plain.rejected_loop_closures.empty());
  EXPECT_TRUE(robust.rejected_loop_closures.empty());
  const double odo = mean_ate(plain.odometry, run);
  EXPECT_GT(odo, 1.0) << "the scenario must drift";
  EXPECT_EQ(robust.loop_closures.size(), plain.loop_closures.size());
  EXPECT_LT(mean_ate(robust.estimate, run), mean_ate(plain.estimate, run) + 0.05)
      << "odometry " << odo << " m";
}

TEST(FingerprintSlam, KernelWeightPruningRemovesADownWeightedNearMissClosure) {
  // A near miss (a p = 1 closure between places 1-2.5 m apart in truth, alone in its window)
  // that the chi2 check keeps but DCS weights below loop_min_kernel_weight: without pruning it
  // stays in the graph (the map world's 5 false edges at weight <= 0.021, session 5); with it,
  // it is removed and the result is the clean run's.
  const RunData& run = scenario_run();
  PreparedRun p = prepare_run(run, kIndexed);
  FingerprintConfig dcs = kIndexed;
  dcs.optimizer.robust = {
      .type = graph::RobustKernelType::kDcs, .delta = 1.0, .odometry_exempt = true};
  FingerprintConfig unpruned = dcs;
  unpruned.loop_min_kernel_weight = 0.0;
  const FingerprintSlamResult clean = estimate(p, dcs);
  ASSERT_GE(clean.loop_closures.size(), 3u);
  EXPECT_TRUE(clean.pruned_loop_closures.empty());  // no true closure is pruned
  const auto travel = [&](std::size_t k) { return p.combined[k].odometry.travel_m; };
  const auto truth_gap = [&](std::size_t a, std::size_t b) {
    return (run.truth[a].pose.translation() - run.truth[b].pose.translation()).norm();
  };
  const std::vector<LoopCandidate> lc_positive = p.lc_positive;
  std::optional<LoopCandidate> planted;
  double planted_weight = 1.0;
  std::size_t tried = 0;
  for (std::size_t i = p.combined.size() * 3 / 4; i > 0 && !planted && tried < 200; --i) {
    const bool alone = std::none_of(lc_positive.begin(), lc_positive.end(), [&](const auto& c) {
      return std::abs(travel(c.i) - travel(i)) < 2.0;
    });
    for (std::size_t j = 0; alone && j < i && travel(i) - travel(j) >= 20.0; j += 7) {
      const double gap = truth_gap(i, j);
      const double turn = std::abs(wrap_angle(run.truth[i].pose.yaw() - run.truth[j].pose.yaw()));
      if (gap < 1.0 || gap > 2.5 || turn > deg_to_rad(30.0)) continue;
      ++tried;
      p.lc_positive = lc_positive;
      p.lc_positive.push_back({i, j, 1.0});
      const FingerprintSlamResult kept = estimate(p, unpruned);
      const auto at = std::find_if(kept.loop_closures.begin(), kept.loop_closures.end(),
                                   [&](const LoopClosure& l) { return l.candidate.i == i; });
      if (at == kept.loop_closures.end()) continue;  // the chi2 check took it
      const std::size_t first_loop = kept.graph.pose_edges().size() - kept.loop_closures.size();
      const double chi2 = graph::edge_chi2(
          kept.graph, kept.graph.pose_edges()[first_loop + std::size_t(at - kept.loop_closures.begin())]);
      const double w = graph::evaluate_kernel(dcs.optimizer.robust, chi2).weight;
      if (w < dcs.loop_min_kernel_weight) {
        planted = LoopCandidate{i, j, 1.0};
        planted_weight = w;
        break;
      }
    }
  }
  ASSERT_TRUE(planted) << "no near miss the chi2 check keeps and DCS weights down";
  p.lc_positive = lc_positive;
  p.lc_positive.push_back(*planted);
  const FingerprintSlamResult pruned = estimate(p, dcs);
  ASSERT_EQ(pruned.pruned_loop_closures.size(), 1u) << "weight " << planted_weight;
  EXPECT_EQ(pruned.pruned_loop_closures[0].candidate, *planted);
  EXPECT_TRUE(pruned.rejected_loop_closures.empty());
  ASSERT_EQ(pruned.loop_closures.size(), clean.loop_closures.size());
  for (std::size_t k = 0; k < clean.estimate.size(); ++k) {
    EXPECT_TRUE(is_near(pruned.estimate[k], clean.estimate[k], 1e-9)) << k;
  }
  const FingerprintSlamResult kept = estimate(p, unpruned);
  EXPECT_EQ(kept.loop_closures.size(), clean.loop_closures.size() + 1);
  FingerprintConfig plain = kIndexed;  // no kernel: no weights, nothing pruned
  EXPECT_TRUE(estimate(p, plain).pruned_loop_closures.empty());
}

TEST(OnlineFingerprintSlam, WithTheBatchModelAddsTheBatchsScreenedLoopClosuresWhileRunning) {
  // Screening on (sequence support, theta_w, chi2 check, DCS with kernel-weight pruning): with
  // the batch's model the online mode settles exactly the batch's loop closures as it goes
  // and ends at the batch's estimate. Before session 6 it screened without support.
  static const RunData run = synthetic_uhf_run(SyntheticConfig{.seed = 5, .inquiries = 1000});
  FingerprintConfig c = kIndexed;
  c.support_min = 1;
  c.optimizer.robust = {
      .type = graph::RobustKernelType::kDcs, .delta = 1.0, .odometry_exempt = true};
  PreparedRun p = prepare_run(run, c);
  const FingerprintSlamResult batch = estimate(p, c);
  FingerprintConfig unsupported = c;
  unsupported.support_min = 0;
  ASSERT_LT(batch.loop_closures.size(), estimate(p, unsupported).loop_closures.size())
      << "support must remove some candidate here, or the test shows nothing";
  ASSERT_GE(batch.loop_closures.size(), 3u);
  const auto odometry = odometry_at_inquiries(run);
  OnlineFingerprintSlam online(c, antenna_count(run), std::move(p.model));
  for (std::size_t k = 0; k < run.uhf_inquiries.size(); ++k) {
    online.add(run.uhf_inquiries[k], odometry[k]);
  }
  // Candidates settle support_max_offset_m + theta_w after their node: the last few metres'
  // ones are the batch's too only once the run ends (finish() then is the batch).
  std::vector<LoopCandidate> settled_batch;
  const double end = odometry.back().travel_m - c.support_max_offset_m - c.screening_window_m;
  for (const LoopClosure& l : batch.loop_closures) {
    if (odometry[l.candidate.i].travel_m < end) settled_batch.push_back(l.candidate);
  }
  std::vector<LoopCandidate> got;
  for (const LoopClosure& l : online.loop_closures()) got.push_back(l.candidate);
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, settled_batch);
  EXPECT_EQ(online.removed_loop_closures().size(),
            batch.rejected_loop_closures.size() + batch.pruned_loop_closures.size());
  if (settled_batch.size() == batch.loop_closures.size()) {
    const std::vector<Pose2> est = online.estimate();
    for (std::size_t k = 0; k < est.size(); ++k) {
      EXPECT_LT((est[k].translation() - batch.estimate[k].translation()).norm(), 1e-3) << k;
    }
  }
}

TEST(OnlineFingerprintSlam, FinishEqualsBatchAndCorrectsOnTheWay) {
  const RunData& run = scenario_run();
  const auto odometry = odometry_at_inquiries(run);
  OnlineFingerprintSlam online(kIndexed, antenna_count(run));
  std::size_t optimizations = 0;
  for (std::size_t k = 0; k < run.uhf_inquiries.size(); ++k) {
    const OnlineStep step = online.add(run.uhf_inquiries[k], odometry[k]);
    EXPECT_EQ(step.index, k);
    optimizations += step.optimized;
  }
  EXPECT_GT(optimizations, 0u);
  EXPECT_EQ(online.estimate().size(), run.uhf_inquiries.size());
  const FingerprintSlamResult batch = run_fingerprint_slam(run, kIndexed);
  const FingerprintSlamResult final_online = online.finish();
  ASSERT_EQ(final_online.loop_closures.size(), batch.loop_closures.size());
  for (std::size_t k = 0; k < batch.estimate.size(); ++k) {
    EXPECT_TRUE(is_near(final_online.estimate[k], batch.estimate[k], 1e-12)) << k;
  }
}

TEST(FingerprintSlam, RunWithoutTagsHasNoLoopClosuresAndSaysWhy) {
  RunData run = synthetic_uhf_run(SyntheticConfig{.seed = 2, .inquiries = 120});
  for (UhfInquiry& q : run.uhf_inquiries) q.antennas.clear();
  const PreparedRun p = prepare_run(run, {});
  EXPECT_EQ(p.empty_inquiries, run.uhf_inquiries.size());
  ASSERT_FALSE(p.notes.empty());
  const FingerprintSlamResult r = estimate(p, {});
  EXPECT_TRUE(r.loop_closures.empty());
  EXPECT_TRUE(is_near(r.estimate.back(), r.odometry.back(), 1e-12));
}

TEST(FingerprintSlam, SingleAntennaRunWorks) {
  SyntheticConfig c{.seed = 3, .inquiries = 300};
  c.T_robot_antennas = {Pose2(0, 0, kPi / 2)};
  const RunData run = synthetic_uhf_run(c);
  const PreparedRun p = prepare_run(run, kIndexed);
  EXPECT_EQ(p.antennas, 1u);
  EXPECT_EQ(p.model.training.features.dim, 2u);
  EXPECT_NO_THROW(estimate(p, kIndexed));
}

TEST(KeyframeGraph, KeyframesAreSpacedByTravelAndLoopsMoveToTheNearestByHand) {
  std::vector<Fingerprint> f(11);
  for (std::size_t k = 0; k < f.size(); ++k) {
    f[k].odometry.travel_m = double(k);
    f[k].odometry.pose = Pose2(double(k), 0.0, 0.0);
  }
  FingerprintConfig c;
  c.graph_keyframe_spacing_m = 3.0;
  const std::vector<std::size_t> keys = keyframes(f, c);
  EXPECT_EQ(keys, (std::vector<std::size_t>{0, 3, 6, 9, 10}));
  EXPECT_EQ(nearest_keyframe(f, keys, 1), 0u);
  EXPECT_EQ(nearest_keyframe(f, keys, 2), 3u);
  EXPECT_EQ(nearest_keyframe(f, keys, 8), 9u);
  // Loop 8 -> 1 (T_1^-1 T_8 = I) becomes 0 -> 9: T_0^-1 T_9 = o_1 o_8^-1 = (+1 m)(+1 m).
  const LoopClosure loop{.candidate = {.i = 8, .j = 1, .posterior = 1.0},
                         .covariance = Vec3(0.01, 0.01, 0.001).asDiagonal()};
  const graph::PoseEdge e = keyframe_loop_edge(f, keys, loop, c);
  EXPECT_EQ(e.from, VertexId{0});
  EXPECT_EQ(e.to, VertexId{9});
  EXPECT_TRUE(is_near(e.measurement, Pose2(2.0, 0.0, 0.0), 1e-12));
  // Variance: the table's 0.01 plus one 1 m odometry step at each end, 2 * 0.05^2.
  EXPECT_NEAR(e.information(0, 0), 1.0 / (0.01 + 2.0 * 0.05 * 0.05), 1e-9);
  const graph::PoseGraph g = build_keyframe_graph(f, {loop}, keys, c);
  EXPECT_EQ(g.poses().size(), keys.size());
  EXPECT_EQ(g.pose_edges().size(), keys.size());  // 4 odometry edges and the loop
}

TEST(KeyframeGraph, ComposesOdometryAndInterpolatesTheCorrection) {
  // A straight run along x, 1 m per step; keyframes 0, 2, 4.
  std::vector<Fingerprint> f(5);
  for (std::size_t k = 0; k < f.size(); ++k) {
    f[k].odometry.travel_m = double(k);
    f[k].odometry.pose = Pose2(double(k), 0.0, 0.0);
  }
  const FingerprintConfig c;
  const std::vector<std::size_t> keys = {0, 2, 4};
  graph::PoseGraph g = build_keyframe_graph(f, {}, keys, c);
  ASSERT_EQ(g.poses().size(), 3u);
  ASSERT_EQ(g.pose_edges().size(), 2u);
  EXPECT_TRUE(is_near(g.pose_edges()[0].measurement, Pose2(2.0, 0.0, 0.0), 1e-12));
  // Information of two 1 m steps: 1 / (2 * 0.05^2) in x and y.
  EXPECT_NEAR(g.pose_edges()[0].information(0, 0), 1.0 / (2.0 * 0.05 * 0.05), 1e-6);
  // Without loop closures the estimate is the odometry.
  const std::vector<Pose2> same = interpolate_keyframes(f, g, keys);
  for (std::size_t k = 0; k < f.size(); ++k) EXPECT_TRUE(is_near(same[k], f[k].odometry.pose, 1e-12));
  // Keyframe 2 moved up by 0.2 m, keyframe 4 by 0.4 m: inquiries 1 and 3 halfway in between.
  g.poses()[1].pose = Pose2(2.0, 0.2, 0.0);
  g.poses()[2].pose = Pose2(4.0, 0.4, 0.0);
  const std::vector<Pose2> moved = interpolate_keyframes(f, g, keys);
  EXPECT_TRUE(is_near(moved[1], Pose2(1.0, 0.1, 0.0), 1e-12));
  EXPECT_TRUE(is_near(moved[3], Pose2(3.0, 0.3, 0.0), 1e-12));
  EXPECT_TRUE(is_near(moved[4], Pose2(4.0, 0.4, 0.0), 1e-12));
}

TEST(KeyframeGraph, GivesAboutTheFullGraphsErrorOnAFixedSeedRun) {
  const RunData& run = scenario_run();
  const PreparedRun p = prepare_run(run, kIndexed);
  const FingerprintSlamResult full = estimate(p, kIndexed);
  FingerprintConfig keyed = kIndexed;
  keyed.graph_keyframe_spacing_m = 5.0;
  const FingerprintSlamResult r = estimate(p, keyed);
  keyed.graph_orientation_first = true;
  const FingerprintSlamResult o = estimate(p, keyed);
  EXPECT_LT(std::abs(mean_ate(o.estimate, run) - mean_ate(full.estimate, run)), 0.05);
  ASSERT_EQ(r.loop_closures.size(), full.loop_closures.size());
  EXPECT_LT(r.graph.poses().size(), full.graph.poses().size() / 4);
  const double e_full = mean_ate(full.estimate, run);
  const double e_key = mean_ate(r.estimate, run);
  EXPECT_LT(std::abs(e_key - e_full), 0.05) << "full " << e_full << " keyframes " << e_key;
}

FingerprintConfig reduced_config() {
  FingerprintConfig c = kIndexed;
  c.graph_keyframe_spacing_m = 5.0;
  c.graph_orientation_first = true;
  c.graph_reduced = true;
  return c;
}

TEST(ReducedGraph, GivesAboutTheKeyframeGraphsErrorOnAFixedSeedRun) {
  const RunData& run = scenario_run();
  const FingerprintConfig reduced = reduced_config();
  FingerprintConfig keyed = reduced;
  keyed.graph_reduced = false;
  const PreparedRun p = prepare_run(run, reduced);
  const FingerprintSlamResult k = estimate(p, keyed);
  const FingerprintSlamResult r = estimate(p, reduced);
  ASSERT_GE(k.loop_closures.size(), 3u);
  EXPECT_EQ(r.loop_closures.size(), k.loop_closures.size());
  EXPECT_TRUE(r.rejected_loop_closures.empty());
  EXPECT_EQ(r.graph.poses().size(), k.graph.poses().size());  // every keyframe is output
  EXPECT_LT(r.graph_places, k.graph_places);
  const double e_key = mean_ate(k.estimate, run);
  const double e_reduced = mean_ate(r.estimate, run);
  EXPECT_LT(e_reduced, e_key + 0.05) << "keyframes " << e_key;
  EXPECT_LT(e_reduced, 0.6 * mean_ate(r.odometry, run));
  // Two dog-leg iterations on the keyframe graph from the relaxed poses end at its optimum.
  FingerprintConfig polished = reduced;
  polished.graph_polish_iterations = 2;
  const FingerprintSlamResult q = estimate(p, polished);
  EXPECT_NEAR(graph::chi2(q.graph), graph::chi2(k.graph), 1e-3 * graph::chi2(k.graph));
  EXPECT_NEAR(mean_ate(q.estimate, run), e_key, 0.005);
}

TEST(ReducedGraph, ConsistencyCheckStillDropsAPlantedFalseLoopClosure) {
  // Merged rigidly, the false closure's keyframe sits at its wrong place; the sweeps over the
  // whole keyframe graph let its odometry pull it back, so its chi2 shows (with 2 sweeps over
  // the merged keyframes alone it stayed at 8.4, below the limit 16.27: measured).
  expect_planted_closure_rejected(reduced_config());
}

TEST(FingerprintSlam, UnknownAntennaAndEmptyRunAreClearErrors) {
  RunData run = synthetic_uhf_run(SyntheticConfig{.seed = 2, .inquiries = 50});
  run.uhf_inquiries[7].antennas.push_back({.antenna = 9, .tags = {}});
  EXPECT_THROW(prepare_run(run, {}), std::invalid_argument);
  run.uhf_inquiries.clear();
  EXPECT_THROW(prepare_run(run, {}), std::invalid_argument);
  EXPECT_THROW(prepare_run(scenario_run(), FingerprintConfig{.k = 0}), ConfigError);
}

}  // namespace
}  // namespace rfidslam::fingerprints
