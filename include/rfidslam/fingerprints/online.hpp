// Online operation of the fingerprint pipeline (beyond the paper, which runs in batch): each
// inquiry is turned into a fingerprint as it arrives, adds its training pairs, is checked for
// loop closures against the model of the moment, and the graph is re-optimised when screened
// loop closures settle. The screening is the batch's: sequence support (config.support_min)
// and the theta_w window, decided once the robot is support_max_offset_m + theta_w past a
// candidate (everything either depends on is known then); after each optimisation the chi2
// check and the kernel-weight pruning (judge_loop_edges) remove loop edges as in batch, but
// warm (from the current solution, not from odometry: latency). With a fixed model (the
// second constructor) the loop closures added while running are the batch's; while learning,
// candidates come from the model of the moment, which the batch's final model may disagree
// with. finish() re-runs the batch steps on everything seen, so the final result equals
// run_fingerprint_slam on the same run.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "rfidslam/fingerprints/config.hpp"
#include "rfidslam/fingerprints/fingerprint.hpp"
#include "rfidslam/fingerprints/pipeline.hpp"
#include "rfidslam/graph/pose_graph.hpp"

namespace rfidslam::fingerprints {

/// What one add() did.
struct OnlineStep {
  std::size_t index = 0;               ///< fingerprint (= inquiry) index
  std::size_t training_rows = 0;       ///< training pairs so far (before outlier removal)
  bool refitted = false;               ///< the model was re-trained in this step
  std::size_t pairs_classified = 0;
  std::size_t new_loop_closures = 0;   ///< screened loop closures that settled in this step
  std::size_t removed_loop_closures = 0;  ///< loop edges the consistency pass removed
  bool optimized = false;
  double seconds = 0.0;                ///< wall-clock latency of this step
};

class OnlineFingerprintSlam {
 public:
  /// Throws ConfigError for a bad config, std::invalid_argument for antennas == 0.
  OnlineFingerprintSlam(const FingerprintConfig& config, std::size_t antennas);
  /// With a model trained before (e.g. on an earlier run of the place, or the batch's): no
  /// training while running. Throws std::invalid_argument for a model without a classifier.
  OnlineFingerprintSlam(const FingerprintConfig& config, std::size_t antennas,
                        ObservationModel model);

  /// Processes the next inquiry with the odometry at its time (odometry_at_inquiries).
  /// Throws std::invalid_argument for an unknown antenna or travel that decreases.
  OnlineStep add(const UhfInquiry& inquiry, const OdometrySample& odometry);

  /// The current estimate, one pose per inquiry so far.
  std::vector<Pose2> estimate() const;
  /// Loop closures in the online graph now (added and not removed).
  const std::vector<LoopClosure>& loop_closures() const { return loops_; }
  /// Loop closures the consistency pass removed while running (chi2 check or kernel weight).
  const std::vector<LoopClosure>& removed_loop_closures() const { return removed_; }
  /// The batch result on everything seen (equals run_fingerprint_slam on the same run).
  FingerprintSlamResult finish() const;

 private:
  void add_training_rows(std::size_t t);
  void maybe_refit();
  void find_candidates(std::size_t t, OnlineStep& step);
  void settle_candidates(OnlineStep& step);
  void extend_graph(std::size_t t);
  void optimize_consistent(OnlineStep& step);

  FingerprintConfig config_;
  std::size_t antennas_;
  std::vector<Fingerprint> raw_;
  std::vector<Fingerprint> combined_;
  TagIndex index_;
  TrainingSet training_;  ///< unscaled rows, growing with each inquiry
  std::size_t rows_at_fit_ = 0;
  std::optional<ObservationModel> model_;
  std::vector<LoopCandidate> candidates_;  ///< sorted by i
  std::size_t settled_ = 0;                ///< candidates_[0, settled_) are decided
  bool learning_ = true;  ///< false: the model was given and is kept
  std::vector<LoopClosure> loops_;
  std::vector<std::size_t> loop_edges_;  ///< graph_.pose_edges() index of loops_[l]
  std::vector<LoopClosure> removed_;
  graph::PoseGraph graph_;
};

/// A whole run fed through the online mode, compared with a batch result of the same run.
struct OnlineReport {
  std::vector<double> latency_s;        ///< per inquiry
  std::size_t online_loop_closures = 0; ///< in the online graph at the end
  std::size_t online_removed_loop_closures = 0;  ///< removed while running (chi2, kernel weight)
  std::size_t online_in_batch = 0;  ///< of the online graph's loop closures, also the batch's
  std::vector<Pose2> online_estimate;   ///< before finish()
  double max_difference_to_batch_m = 0.0;  ///< finish() vs batch, largest position difference
  bool same_loop_closures = false;         ///< finish() and batch chose the same edges
};

/// Runs `run` inquiry by inquiry and compares finish() with `batch`.
OnlineReport run_online(const Run& run, const FingerprintConfig& config,
                        const FingerprintSlamResult& batch);

}  // namespace rfidslam::fingerprints
