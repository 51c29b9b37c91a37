// `rfidslam track RUN --out OUT`: Kleiner's pose tracking (odometry, IMU, slip detector, scan
// matching) on a run folder, a CARMEN log or a scan JSON. Writes the tracked trajectory
// (TUM), the dead-reckoning one, covariances, the scan and slip logs, tag passages,
// metrics.json (errors against ground truth and relation files) and a map picture.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

#include "command.hpp"
#include "rfidslam/experiments/tracking_outputs.hpp"
#include "rfidslam/io/atomic_file.hpp"
#include "rfidslam/io/carmen.hpp"
#include "rfidslam/tracking/tracker.hpp"

namespace rfidslam::app {
namespace {

namespace ex = experiments;

struct TrackArgs {
  std::string run;
  std::string out;
  std::string slip_model;
  std::string relations;
  bool no_slip = false;
  bool no_scan_matching = false;
  bool no_imu = false;
  bool imu_heading = false;
  bool default_motion_noise = false;
  double laser_range_m = 0.0;
  double search_linear_m = -1.0;
  double search_angular_deg = -1.0;
  double max_far_fraction = -1.0;
  double match_range_margin_m = -1.0;
  double likelihood_sigma_m = -1.0;
  double keyframe_distance_m = -1.0;
  int window_keyframes = -1;
  std::optional<double> normal_angle_limit_deg;
  double relation_gap_s = 1.0;
};

// --normal-angle-limit in degrees: a number in [0, 180] (180 = off, the default).
double normal_angle_limit_rad(double deg) {
  if (!std::isfinite(deg) || deg < 0.0 || deg > 180.0) {
    throw UsageError("track: --normal-angle-limit must be a number of degrees in [0, 180] (180 = off), got " +
                     std::to_string(deg));
  }
  return deg_to_rad(deg);
}

tracking::TrackerConfig make_config(const TrackArgs& a, const Run& run,
                                    std::optional<double> normal_limit_rad) {
  tracking::TrackerConfig config = ex::default_tracker_config(run, !a.default_motion_noise);
  config.use_slip_detector = !a.no_slip;
  config.use_scan_matching = !a.no_scan_matching;
  config.use_imu = !a.no_imu;
  config.heading_from_imu = a.imu_heading;
  if (a.search_linear_m >= 0.0) config.scan_matcher.search_linear_m = a.search_linear_m;
  if (a.search_angular_deg >= 0.0) config.scan_matcher.search_angular_rad = deg_to_rad(a.search_angular_deg);
  if (a.max_far_fraction >= 0.0) config.scan_matcher.max_far_fraction = a.max_far_fraction;
  if (a.match_range_margin_m >= 0.0) config.scan_matcher.match_range_margin_m = a.match_range_margin_m;
  if (a.likelihood_sigma_m > 0.0) config.scan_matcher.likelihood_sigma_m = a.likelihood_sigma_m;
  if (a.keyframe_distance_m > 0.0) config.scan_matcher.keyframe_distance_m = a.keyframe_distance_m;
  if (a.window_keyframes > 0) config.scan_matcher.window_keyframes = static_cast<std::size_t>(a.window_keyframes);
  if (normal_limit_rad) config.scan_matcher.normal_angle_limit_rad = *normal_limit_rad;
  config.validate();
  return config;
}

void run_track(const TrackArgs& a) {
  // Checked before the run is read, so that a bad value is reported as such.
  std::optional<double> normal_limit_rad;
  if (a.normal_angle_limit_deg) normal_limit_rad = normal_angle_limit_rad(*a.normal_angle_limit_deg);
  Run run = io::read_any_run(a.run);
  if (a.laser_range_m > 0.0) io::clip_laser_range(run, a.laser_range_m);
  const tracking::TrackerConfig config = make_config(a, run, normal_limit_rad);
  const std::optional<tracking::SlipModel> model = ex::read_slip_model(a.slip_model);
  const auto start = std::chrono::steady_clock::now();
  const tracking::TrackResult result = tracking::track(run, config, model ? &*model : nullptr);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  io::Metrics metrics = ex::track_metrics(a.run, run, result, config, seconds);
  metrics.input("slip_model", a.slip_model.empty() ? "none" : a.slip_model);
  metrics.input("laser_range_m", a.laser_range_m);
  metrics.input("motion_noise",
                !a.default_motion_noise && ex::simulated_robot(run) ? "robot_config" : "default");
  if (!a.relations.empty()) {
    ex::add_relation_metrics(metrics, a.relations, a.relation_gap_s, run, result);
  }
  const double map_range_m =
      a.laser_range_m > 0.0 || run.scans.empty()
          ? a.laser_range_m
          : std::min(run.scans.front().range_max_m, 10.0);
  io::AtomicDirectory out(a.out);
  ex::write_track_outputs(out.path(), run, result, config, metrics, map_range_m);
  out.commit();
  std::cout << metrics.json().dump() << '\n';
}

void add_track_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("track", "Track a run's pose: odometry, IMU, slip detector, scan matching");
  auto a = std::make_shared<TrackArgs>();
  cmd->add_option("run", a->run, "run folder, CARMEN log (.log, .clf, .gz) or scan JSON")->required();
  cmd->add_option("--out", a->out, "output folder (written atomically)")->required();
  cmd->add_option("--slip-model", a->slip_model, "slip model from `rfidslam train-slip`");
  cmd->add_option("--relations", a->relations, "Kümmerle relation file: adds the relation metric");
  cmd->add_option("--relation-gap", a->relation_gap_s, "largest gap [s] between poses to interpolate a relation end");
  cmd->add_flag("--no-slip-detector", a->no_slip, "do not detect slip");
  cmd->add_flag("--no-scan-matching", a->no_scan_matching, "odometry (and IMU) only");
  cmd->add_flag("--no-imu", a->no_imu, "turn from the encoders even when an IMU is present");
  cmd->add_flag("--imu-heading", a->imu_heading,
                "the IMU's yaw is the absolute heading: start at the first IMU yaw, not the start pose's");
  cmd->add_flag("--default-motion-noise", a->default_motion_noise,
                "the generic motion noise even when run.yaml carries the simulated robot's config");
  cmd->add_option("--laser-range", a->laser_range_m, "clip the laser to this range [m] (e.g. 4 for a Hokuyo URG)");
  cmd->add_option("--search-linear", a->search_linear_m, "scan matcher search window +- [m]");
  cmd->add_option("--search-angular", a->search_angular_deg, "scan matcher search window +- [deg]");
  cmd->add_option("--max-far-fraction", a->max_far_fraction, "skip scans with more max-range beams than this share");
  cmd->add_option("--match-range-margin", a->match_range_margin_m, "points this close to the range limit are mapped, not matched [m]");
  cmd->add_option("--likelihood-sigma", a->likelihood_sigma_m, "smoothing of the scan matcher's likelihood field [m]");
  cmd->add_option("--keyframe-distance", a->keyframe_distance_m, "new local-map keyframe after this travel [m]");
  cmd->add_option("--window-keyframes", a->window_keyframes, "keyframe scans in the local map");
  cmd->add_option("--normal-angle-limit", a->normal_angle_limit_deg,
                  "match a scan point only to map cells whose surface normal lies within this many "
                  "degrees of its own (45-degree sectors; 180 = off, the default)");
  cmd->callback([a] { run_track(*a); });
}

RFIDSLAM_REGISTER_COMMAND("", add_track_command);

}  // namespace
}  // namespace rfidslam::app
