// What `rfidslam track` (and the commands that track before they do more) need around the
// tracker: the default settings for an input, the slip model file, metrics.json and the files
// of a tracking run: the tracked and dead-reckoning trajectories (TUM), covariances, the scan
// and slip logs, tag passages (CSV), config.json and a map picture (docs/formats.md).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "rfidslam/core/run_data.hpp"
#include "rfidslam/io/metrics.hpp"
#include "rfidslam/sim/robot_config.hpp"
#include "rfidslam/tracking/slip_detector.hpp"
#include "rfidslam/tracking/tracker.hpp"

namespace rfidslam::experiments {

/// The slip model saved by `rfidslam train-slip` at `path`; none when the path is empty.
std::optional<tracking::SlipModel> read_slip_model(const std::string& path);

/// The simulated robot's config that `rfidslam simulate` stores in run.yaml (none for logs).
std::optional<sim::RobotConfig> simulated_robot(const Run& run);

/// Defaults for the input: start at the first truth (or odometry) pose. With `robot_noise` a
/// simulated run is tracked with its robot's own motion noise (motion_noise_of; docs/tracking.md,
/// session 4). Logs whose scans are far apart (odometry poses, no wheel ticks: the subsampled
/// Intel JSON) get a window from the median step, no odometry gate and session 2's fusion.
tracking::TrackerConfig default_tracker_config(const Run& run, bool robot_noise = true);

/// metrics.json of a tracking run (docs/formats.md): counts of scans by what happened to them,
/// errors of the tracked and dead-reckoning trajectories against truth when the run has it
/// (no alignment: tracking starts at the true start pose), and the mean NEES.
io::Metrics track_metrics(const std::string& input, const Run& run,
                          const tracking::TrackResult& result,
                          const tracking::TrackerConfig& config, double seconds);

/// Adds Kümmerle's relation metric of the tracked and the dead-reckoning trajectory. Relation
/// ends are interpolated between the two poses around them when those lie at most gap_s apart
/// (eval::relation_error); the relation file's stamps are shifted by the run's time origin.
void add_relation_metrics(io::Metrics& metrics, const std::filesystem::path& relations,
                          double gap_s, const Run& run, const tracking::TrackResult& result);

/// config.json: every tracker setting that shaped the result.
nlohmann::ordered_json tracker_config_json(const tracking::TrackerConfig& config);

/// Writes trajectory.tum, odometry.tum, covariances.csv, scans.csv, slip_log.csv,
/// tag_passages.csv, metrics.json, config.json and (if the run has scans) map.png, built from the
/// tracked poses with beams up to map_range_m, into out_dir (each file atomically).
void write_track_outputs(const std::filesystem::path& out_dir, const Run& run,
                         const tracking::TrackResult& result,
                         const tracking::TrackerConfig& config, const io::Metrics& metrics,
                         double map_range_m);

}  // namespace rfidslam::experiments
