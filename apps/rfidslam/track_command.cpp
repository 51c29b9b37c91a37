// `rfidslam track RUN --out OUT`: Kleiner's pose tracking (odometry, IMU, slip detector, scan
// matching) on a run folder, a CARMEN log or a scan JSON. Writes the tracked trajectory
// (TUM), the dead-reckoning one, covariances, the scan and slip logs, tag passages,
// metrics.json (errors against ground truth and relation files) and a map picture.
#include <Eigen/LU>
#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "command.hpp"
#include "rfidslam/eval/ate.hpp"
#include "rfidslam/eval/nees.hpp"
#include "rfidslam/eval/relation_error.hpp"
#include "rfidslam/io/atomic_file.hpp"
#include "rfidslam/io/carmen.hpp"
#include "rfidslam/io/metrics.hpp"
#include "rfidslam/io/run_io.hpp"
#include "rfidslam/io/text_reader.hpp"
#include "rfidslam/io/tum_io.hpp"
#include "rfidslam/mapping/map_builder.hpp"
#include "rfidslam/tracking/tracker.hpp"
#include "rfidslam/viz/map_render.hpp"
#include "rfidslam/viz/map_scene.hpp"
#include "track_common.hpp"

namespace rfidslam::app {
namespace {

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
  double relation_gap_s = 1.0;
};

tracking::TrackerConfig make_config(const TrackArgs& a, const Run& run) {
  tracking::TrackerConfig config = default_tracker_config(run, !a.default_motion_noise);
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
  config.validate();
  return config;
}

std::string covariances_csv(const tracking::TrackResult& r) {
  std::string out = "t_s,xx,xy,xyaw,yy,yyaw,yawyaw,since_tag_xx,since_tag_yy,since_tag_yawyaw\n";
  for (const tracking::TrackedPose& p : r.poses) {
    const Cov3& c = p.estimate.cov;
    const Cov3& s = p.cov_since_tag;
    for (double v : {p.t_s, c(0, 0), c(0, 1), c(0, 2), c(1, 1), c(1, 2), c(2, 2), s(0, 0), s(1, 1)}) {
      io::append_real(out, v);
      out += ',';
    }
    io::append_real(out, s(2, 2));
    out += '\n';
  }
  return out;
}

std::string scans_csv(const tracking::TrackResult& r) {
  std::string out = "t_s,status,score,far_fraction,keyframe\n";
  for (const tracking::ScanLogEntry& e : r.scans) {
    io::append_real(out, e.t_s);
    out += std::string(",") + tracking::to_string(e.status) + ",";
    io::append_real(out, e.score);
    out += ',';
    io::append_real(out, e.far_fraction);
    out += e.keyframe ? ",1\n" : ",0\n";
  }
  return out;
}

std::string slips_csv(const tracking::TrackResult& r) {
  std::string out = "t_begin_s,t_end_s,wheel_distance_m\n";
  for (const tracking::SlipInterval& s : r.slips) {
    for (double v : {s.t_begin_s, s.t_end_s}) {
      io::append_real(out, v);
      out += ',';
    }
    io::append_real(out, s.wheel_distance_m);
    out += '\n';
  }
  return out;
}

std::string passages_csv(const tracking::TrackResult& r) {
  std::string out = "tag,t_s,reads,x,y,yaw,previous_tag,dx,dy,dyaw,cov_dxdx,cov_dxdy,cov_dydy\n";
  for (const tracking::TagPassage& p : r.tag_passages) {
    out += std::to_string(p.tag.value) + ",";
    io::append_real(out, p.t_s);
    out += "," + std::to_string(p.reads);
    for (double v : {p.pose.pose.x(), p.pose.pose.y(), p.pose.pose.yaw()}) {
      out += ',';
      io::append_real(out, v);
    }
    out += "," + (p.previous_tag ? std::to_string(p.previous_tag->value) : std::string());
    for (double v : {p.displacement.x(), p.displacement.y(), p.displacement.z(), p.displacement_cov(0, 0),
                     p.displacement_cov(0, 1), p.displacement_cov(1, 1)}) {
      out += ',';
      io::append_real(out, v);
    }
    out += '\n';
  }
  return out;
}

// Kümmerle's relation metric of the tracked and the dead-reckoning trajectory. Relation ends
// are interpolated between the two poses around them when those lie at most
// relation_gap_s apart (eval::relation_error).
void add_relation_metrics(io::Metrics& m, const TrackArgs& a, const Run& run, const Trajectory& tracked,
                          const Trajectory& odometry) {
  const auto origin_it = run.info.parameters.find(std::string(io::kTimeOriginKey));
  const double origin = origin_it == run.info.parameters.end() ? 0.0 : std::stod(origin_it->second);
  std::vector<eval::Relation> relations;
  for (const io::LogRelation& r : io::read_relations(a.relations)) {
    relations.push_back({r.t1_s - origin, r.t2_s - origin, r.T_1_2});
  }
  m.input("relations", a.relations).input("relation_gap_s", a.relation_gap_s);
  for (const auto& [prefix, trajectory] : {std::pair{"", &tracked}, std::pair{"dead_reckoning_", &odometry}}) {
    const eval::RelationErrorResult e = eval::relation_error(*trajectory, relations, a.relation_gap_s);
    m.error(std::string(prefix) + "relation_translation_m", e.translation_m);
    m.error(std::string(prefix) + "relation_rotation_deg", e.rotation_deg);
    m.count(std::string(prefix) + "relations_skipped", e.skipped);
  }
}

void render(const std::filesystem::path& path, const Run& run, const Trajectory& tracked,
            const Trajectory& odometry, double max_range_m) {
  mapping::MapBuildConfig map_config;
  map_config.max_range_m = max_range_m;
  const mapping::BuiltMap map = mapping::build_map(run.scans, tracked, run.info.robot_description.T_robot_laser, map_config);
  viz::MapScene scene;
  scene.title = "rfidslam track: local map from the tracked poses";
  scene.background = viz::occupancy_background(map.grid.to_ros());
  scene.trajectories.push_back(viz::trajectory_polyline("dead reckoning", odometry, viz::rgb(200, 60, 40)));
  if (!run.truth.empty()) {
    scene.trajectories.push_back(viz::trajectory_polyline("ground truth", to_trajectory(run.truth), viz::rgb(40, 160, 60)));
  }
  scene.trajectories.push_back(viz::trajectory_polyline("tracked", tracked, viz::rgb(30, 90, 220)));
  viz::render_map(scene, path);
}

void run_track(const TrackArgs& a) {
  Run run = load_any_run(a.run);
  if (a.laser_range_m > 0.0) io::clip_laser_range(run, a.laser_range_m);
  tracking::TrackerConfig config = make_config(a, run);
  const std::optional<tracking::SlipModel> model = load_slip_model(a.slip_model);
  const auto start = std::chrono::steady_clock::now();
  const tracking::TrackResult result = tracking::track(run, config, model ? &*model : nullptr);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const Trajectory tracked = tracked_trajectory(result);
  const Trajectory odometry = dead_reckoning_trajectory(result);

  io::AtomicDirectory out(a.out);
  io::write_tum(out.path() / "trajectory.tum", tracked);
  io::write_tum(out.path() / "odometry.tum", odometry);
  io::write_file_atomic(out.path() / "covariances.csv", covariances_csv(result));
  io::write_file_atomic(out.path() / "scans.csv", scans_csv(result));
  io::write_file_atomic(out.path() / "slip_log.csv", slips_csv(result));
  io::write_file_atomic(out.path() / "tag_passages.csv", passages_csv(result));
  io::Metrics metrics = track_metrics(a.run, run, result, config, seconds);
  metrics.input("slip_model", a.slip_model.empty() ? "none" : a.slip_model);
  metrics.input("laser_range_m", a.laser_range_m);
  metrics.input("motion_noise", !a.default_motion_noise && simulated_robot(run) ? "robot_config" : "default");
  if (!a.relations.empty()) add_relation_metrics(metrics, a, run, tracked, odometry);
  metrics.write(out.path() / "metrics.json");
  io::write_json(out.path() / "config.json", config_json(config));
  if (!run.scans.empty()) {
    render(out.path() / "map.png", run, tracked, odometry,
           a.laser_range_m > 0.0 ? a.laser_range_m : std::min(run.scans.front().range_max_m, 10.0));
  }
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
  cmd->callback([a] { run_track(*a); });
}

RFIDSLAM_REGISTER_COMMAND("", add_track_command);

}  // namespace
}  // namespace rfidslam::app
