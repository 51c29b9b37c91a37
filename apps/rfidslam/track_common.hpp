// Helpers shared by the tracking commands (track, train-slip): loading any kind of run,
// default tracker settings per input, trajectories of a result and metrics as JSON.
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rfidslam/core/trajectory.hpp"
#include "rfidslam/eval/ate.hpp"
#include "rfidslam/eval/nees.hpp"
#include "rfidslam/experiments/tracking_experiments.hpp"
#include "rfidslam/io/carmen.hpp"
#include "rfidslam/io/metrics.hpp"
#include "rfidslam/io/run_io.hpp"
#include "rfidslam/io/sim_config_io.hpp"
#include "rfidslam/io/text_reader.hpp"
#include "rfidslam/tracking/slip_detector.hpp"
#include "rfidslam/tracking/tracker.hpp"

namespace rfidslam::app {

/// A run folder, a scan JSON (by extension or a leading '{') or a CARMEN log.
inline Run load_any_run(const std::filesystem::path& path) {
  if (std::filesystem::is_directory(path)) return io::read_run(path);
  std::ifstream in(path);
  char first = 0;
  in >> first;
  if (path.extension() == ".json" || first == '{') return io::read_scan_json(path);
  return io::read_carmen_log(path);
}

/// Defaults for the input: start at the first truth (or odometry) pose; logs whose scans are
/// far apart (subsampled logs such as the intel JSON) get a wider scan-matcher window.
/// The slip model saved by `rfidslam train-slip` at `path`; none when the path is empty.
inline std::optional<tracking::SlipModel> load_slip_model(const std::string& path) {
  if (path.empty()) return std::nullopt;
  return tracking::slip_model_from_text(io::read_text_file(path), path);
}

/// The simulated robot's config that `rfidslam simulate` stores in run.yaml (none for logs).
inline std::optional<sim::RobotConfig> simulated_robot(const Run& run) {
  const auto it = run.info.parameters.find("robot_config");
  if (it == run.info.parameters.end()) return std::nullopt;
  return io::parse_robot_config(it->second, "run.yaml robot_config");
}

/// With `robot_noise`, a simulated run is tracked with its robot's own motion noise
/// (experiments::motion_noise_of; docs/tracking.md, session 4), others with the defaults.
inline tracking::TrackerConfig default_tracker_config(const Run& run, bool robot_noise = true) {
  tracking::TrackerConfig config;
  if (robot_noise) {
    if (const std::optional<sim::RobotConfig> robot = simulated_robot(run)) {
      config.motion = experiments::motion_noise_of(*robot, config.scan_matcher.keyframe_distance_m, config.motion);
    }
  }
  if (!run.truth.empty()) {
    config.start_pose = run.truth.front().pose;
  } else if (run.wheel_ticks.size() < 2 && !run.odometry.empty()) {
    config.start_pose = run.odometry.front().pose;
  }
  if (run.wheel_ticks.size() < 2 && run.odometry.size() >= 2) {
    std::vector<double> steps;
    for (std::size_t i = 1; i < run.odometry.size(); ++i) {
      steps.push_back((run.odometry[i].pose.translation() - run.odometry[i - 1].pose.translation()).norm());
    }
    std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
    const double median_step = steps[steps.size() / 2];
    config.scan_matcher.search_linear_m = std::clamp(0.5 * median_step, 0.2, 1.0);
    config.scan_matcher.search_angular_rad = deg_to_rad(median_step > 0.2 ? 12.0 : 6.0);
    // A log's odometry poses between sparse scans carry no calibrated noise model: search the
    // whole window instead of the prior's 3 sigma (Intel: 0.247 -> 0.182 m with it off).
    config.scan_matcher.window_sigmas = 0.0;
    // For the same reason no odometry gate (with it 380 of Intel's 910 matches were rejected:
    // 1.32 m), and session 2's fusion and keyframe policy (with this session's: 0.229 m).
    config.match_gate_chi2 = 0.0;
    config.fuse_match_with_odometry = false;
    config.keyframe_on_odometry_travel = false;
  }
  return config;
}

inline Trajectory tracked_trajectory(const tracking::TrackResult& r) {
  Trajectory t;
  for (const tracking::TrackedPose& p : r.poses) t.push_back({p.t_s, p.estimate.pose});
  return t;
}

inline Trajectory dead_reckoning_trajectory(const tracking::TrackResult& r) {
  Trajectory t;
  for (const tracking::TrackedPose& p : r.poses) t.push_back({p.t_s, p.dead_reckoning});
  return t;
}

/// Errors of a trajectory against ground truth, without alignment (tracking starts at the
/// true start pose): position [m] and heading [deg] per pose. `prefix` names the estimate.
inline void add_truth_errors(io::Metrics& m, const std::string& prefix, const Trajectory& estimate,
                             const Run& run) {
  const eval::AteResult e =
      eval::absolute_trajectory_error(estimate, to_trajectory(run.truth), {.alignment = eval::AlignmentMode::kNone});
  m.error(prefix + "position_m", e.position_m);
  m.error(prefix + "heading_deg", e.heading_deg);
  std::vector<double> last;
  if (!e.position_errors_m.empty()) last.push_back(e.position_errors_m.back());
  m.error(prefix + "final_position_m", eval::error_stats(last));
}

/// Mean NEES of the tracked poses against truth, with its 95 % bounds.
inline nlohmann::ordered_json nees_json(const tracking::TrackResult& r, const Run& run) {
  const Trajectory truth = to_trajectory(run.truth);
  std::vector<double> values;
  for (const tracking::TrackedPose& p : r.poses) {
    const std::optional<Pose2> t = interpolate(truth, p.t_s, 0.1);
    if (t && p.estimate.cov.determinant() > 0.0) values.push_back(eval::nees(p.estimate, *t));
  }
  if (values.empty()) return nullptr;
  const eval::NeesSummary s = eval::summarize_nees(values, 3);
  return {{"mean", s.mean}, {"count", s.count}, {"lower", s.bounds.lower}, {"upper", s.bounds.upper},
          {"consistent", s.consistent}};
}

/// metrics.json of a tracking run (docs/formats.md): counts of scans by what happened to them,
/// errors of the tracked and dead-reckoning trajectories against truth when the run has it.
inline io::Metrics track_metrics(const std::string& input, const Run& run, const tracking::TrackResult& r,
                                 const tracking::TrackerConfig& config, double seconds) {
  using tracking::ScanStatus;
  io::Metrics m("rfidslam track");
  m.input("run", input).input("scan_matching", config.use_scan_matching).input("slip_detector", config.use_slip_detector);
  m.count("poses", r.poses.size()).count("scans", r.scans.size());
  for (ScanStatus s : {ScanStatus::kMatched, ScanStatus::kMapStarted, ScanStatus::kSkippedFar, ScanStatus::kRejected}) {
    m.count(std::string("scans_") + tracking::to_string(s), r.count(s));
  }
  m.count("slip_intervals", r.slips.size()).count("tag_passages", r.tag_passages.size());
  m.timing("total", seconds);
  m.results()["odometry_source"] = r.odometry_source;
  m.results()["orientation_source"] = r.orientation_source;
  if (!run.truth.empty()) {
    add_truth_errors(m, "", tracked_trajectory(r), run);
    add_truth_errors(m, "dead_reckoning_", dead_reckoning_trajectory(r), run);
    m.results()["nees"] = nees_json(r, run);
  }
  return m;
}

inline nlohmann::ordered_json config_json(const tracking::TrackerConfig& c) {
  const tracking::ScanMatcherConfig& s = c.scan_matcher;
  const tracking::MotionNoise& n = c.motion;
  return {{"use_scan_matching", c.use_scan_matching},
          {"use_imu", c.use_imu},
          {"use_slip_detector", c.use_slip_detector},
          {"track_width_scale", c.track_width_scale},
          {"tag_passage_gap_s", c.tag_passage_gap_s},
          {"start_pose", {c.start_pose.x(), c.start_pose.y(), c.start_pose.yaw()}},
          {"heading_from_imu", c.heading_from_imu},
          {"match_gate_chi2", c.match_gate_chi2},
          {"motion", {{"sigma_d_m_per_sqrt_m", n.sigma_d_m_per_sqrt_m},
                      {"sigma_lateral_m_per_sqrt_m", n.sigma_lateral_m_per_sqrt_m},
                      {"sigma_alpha_rad_per_sqrt_m", n.sigma_alpha_rad_per_sqrt_m},
                      {"sigma_alpha_rad_per_sqrt_rad", n.sigma_alpha_rad_per_sqrt_rad},
                      {"sigma_imu_rad_per_sqrt_s", n.sigma_imu_rad_per_sqrt_s},
                      {"slip_sigma_m_per_sqrt_m", n.slip_sigma_m_per_sqrt_m},
                      {"imu_yaw_white_rad", n.imu_yaw_white_rad}}},
          {"scan_matcher", {{"resolution_m", s.resolution_m},
                            {"likelihood_sigma_m", s.likelihood_sigma_m},
                            {"window_keyframes", s.window_keyframes},
                            {"keyframe_distance_m", s.keyframe_distance_m},
                            {"keyframe_angle_rad", s.keyframe_angle_rad},
                            {"search_linear_m", s.search_linear_m},
                            {"search_angular_rad", s.search_angular_rad},
                            {"max_far_fraction", s.max_far_fraction},
                            {"max_point_range_m", s.max_point_range_m},
                            {"min_score", s.min_score},
                            {"covariance_scale", s.covariance_scale}}}};
}

}  // namespace rfidslam::app
