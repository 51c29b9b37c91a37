// What `rfidslam slam fingerprints` computes and writes, shared with the demo: the pipeline on
// one run, the tag map, the errors against ground truth when the run has it, optionally the
// online mode; then the output folder: trajectory.tum, odometry.tum, graph.g2o,
// loop_closures.csv, tags.csv, metrics.json, trajectory.png (docs/formats.md).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "rfidslam/core/run_data.hpp"
#include "rfidslam/experiments/fingerprint_evaluation.hpp"
#include "rfidslam/fingerprints/config.hpp"
#include "rfidslam/fingerprints/online.hpp"
#include "rfidslam/fingerprints/pipeline.hpp"
#include "rfidslam/fingerprints/tag_mapping.hpp"

namespace rfidslam::experiments {

struct FingerprintOutcome {
  fingerprints::PreparedRun prepared;
  fingerprints::FingerprintSlamResult result;
  std::vector<fingerprints::TagEstimate> tags;
  std::optional<FingerprintMetrics> metrics;       ///< when the run has ground truth
  std::optional<fingerprints::OnlineReport> online;  ///< when asked for
  bool imu_heading = false;  ///< the odometry's heading came from the run's IMU
};

/// The run as the pipeline reads it: a robot with an IMU turns by the IMU (the tracker's wheel
/// distance and IMU heading, no scan matching, no slip detector, from the first odometry pose),
/// since wheel odometry invents turns where wheels slip; a run without one (the Vorst robot,
/// like the paper's) is returned as it is.
Run with_imu_heading(const Run& run);

/// Runs the pipeline, the tag mapping pass and (with truth) the evaluation on `run`, with the
/// odometry of with_imu_heading.
FingerprintOutcome run_fingerprint_outcome(const Run& run,
                                           const fingerprints::FingerprintConfig& config,
                                           bool online = false);

/// The metrics.json object.
nlohmann::json fingerprint_metrics(const FingerprintOutcome& outcome);

/// Writes the output folder `dir` atomically (all files or none). Throws IoError.
void write_fingerprint_outputs(const std::filesystem::path& dir, const Run& run,
                               const FingerprintOutcome& outcome);

}  // namespace rfidslam::experiments
