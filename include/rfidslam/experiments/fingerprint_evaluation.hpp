// Errors of a fingerprint-SLAM result against a run's ground truth, as Vorst & Zell report
// them: residual Cartesian error per node after rigid alignment (estimate and odometry), the
// number and error of the inferred loop-closure constraints, and the tag map's error.
// Lives in experiments (not fingerprints) because it needs eval; the pipeline does not.
#pragma once

#include <cstddef>
#include <vector>

#include "rfidslam/core/run_data.hpp"
#include "rfidslam/eval/error_stats.hpp"
#include "rfidslam/fingerprints/pipeline.hpp"
#include "rfidslam/fingerprints/tag_mapping.hpp"

namespace rfidslam::experiments {

/// One inferred constraint measured against truth: the true distance and turn between its
/// two poses (the constraint claims 0 for both).
struct LoopClosureError {
  fingerprints::LoopCandidate candidate;
  double translation_m = 0.0;
  double rotation_rad = 0.0;
  bool is_false = false;  ///< translation_m > false_loop_m
};

struct FingerprintMetrics {
  eval::ErrorStats estimate_m;    ///< per node, after rigid alignment
  eval::ErrorStats odometry_m;    ///< per node, after rigid alignment
  eval::ErrorStats estimate_heading_deg;
  Pose2 T_truth_estimate;         ///< the alignments applied
  Pose2 T_truth_odometry;
  std::vector<LoopClosureError> loops;
  std::size_t false_loops = 0;
  double loop_translation_mean_m = 0.0;  ///< 0 without loops
  double loop_rotation_mean_deg = 0.0;
  eval::ErrorStats tags_m;        ///< mapped tags with truth, in the estimate's alignment
  std::size_t tags_mapped = 0;
};

/// run.truth interpolated at each UHF inquiry's time. Throws std::invalid_argument when an
/// inquiry lies outside the ground truth.
std::vector<Pose2> truth_at_inquiries(const Run& run);

/// Compares against run.truth (interpolated at the inquiry times). `tags` may be empty.
/// Throws std::invalid_argument if the run has no ground truth.
FingerprintMetrics evaluate_against_truth(const fingerprints::FingerprintSlamResult& result, const Run& run,
                                          const std::vector<fingerprints::TagEstimate>& tags,
                                          double false_loop_m = 1.0);

}  // namespace rfidslam::experiments
