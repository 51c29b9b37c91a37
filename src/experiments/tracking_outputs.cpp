#include "rfidslam/experiments/tracking_outputs.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "rfidslam/eval/ate.hpp"
#include "rfidslam/eval/nees.hpp"
#include "rfidslam/eval/relation_error.hpp"
#include "rfidslam/experiments/tracking_experiments.hpp"
#include "rfidslam/io/atomic_file.hpp"
#include "rfidslam/io/carmen.hpp"
#include "rfidslam/io/sim_config_io.hpp"
#include "rfidslam/io/text_reader.hpp"
#include "rfidslam/io/tum_io.hpp"
#include "rfidslam/mapping/map_builder.hpp"
#include "rfidslam/tracking/track_trajectories.hpp"
#include "rfidslam/viz/map_render.hpp"
#include "rfidslam/viz/map_scene.hpp"

namespace rfidslam::experiments {
namespace {

using tracking::dead_reckoning_trajectory;
using tracking::tracked_trajectory;

double median_odometry_step_m(const Run& run) {
  std::vector<double> steps;
  for (std::size_t i = 1; i < run.odometry.size(); ++i) {
    steps.push_back(
        (run.odometry[i].pose.translation() - run.odometry[i - 1].pose.translation()).norm());
  }
  const auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), middle, steps.end());
  return *middle;
}

// Errors of a trajectory against ground truth: position [m], heading [deg] and final position.
void add_truth_errors(io::Metrics& m, const std::string& prefix, const Trajectory& estimate,
                      const Run& run) {
  const eval::AteResult e = eval::absolute_trajectory_error(
      estimate, to_trajectory(run.truth), {.alignment = eval::AlignmentMode::kNone});
  m.error(prefix + "position_m", e.position_m);
  m.error(prefix + "heading_deg", e.heading_deg);
  std::vector<double> last;
  if (!e.position_errors_m.empty()) last.push_back(e.position_errors_m.back());
  m.error(prefix + "final_position_m", eval::error_stats(last));
}

// Mean NEES of the tracked poses against truth, with its 95 % bounds.
nlohmann::ordered_json nees_json(const tracking::TrackResult& r, const Run& run) {
  const Trajectory truth = to_trajectory(run.truth);
  std::vector<double> values;
  for (const tracking::TrackedPose& p : r.poses) {
    const std::optional<Pose2> t = interpolate(truth, p.t_s, 0.1);
    if (t && p.estimate.cov.determinant() > 0.0) values.push_back(eval::nees(p.estimate, *t));
  }
  if (values.empty()) return nullptr;
  const eval::NeesSummary s = eval::summarize_nees(values, 3);
  return {{"mean", s.mean},
          {"count", s.count},
          {"lower", s.bounds.lower},
          {"upper", s.bounds.upper},
          {"consistent", s.consistent}};
}

// Appends values as CSV fields, each after a comma.
void append_fields(std::string& out, std::initializer_list<double> values) {
  for (double v : values) {
    out += ',';
    io::append_real(out, v);
  }
}

std::string covariances_csv(const tracking::TrackResult& r) {
  std::string out = "t_s,xx,xy,xyaw,yy,yyaw,yawyaw,since_tag_xx,since_tag_yy,since_tag_yawyaw\n";
  for (const tracking::TrackedPose& p : r.poses) {
    const Cov3& c = p.estimate.cov;
    const Cov3& s = p.cov_since_tag;
    io::append_real(out, p.t_s);
    append_fields(out, {c(0, 0), c(0, 1), c(0, 2), c(1, 1), c(1, 2), c(2, 2), s(0, 0), s(1, 1),
                        s(2, 2)});
    out += '\n';
  }
  return out;
}

std::string scans_csv(const tracking::TrackResult& r) {
  std::string out = "t_s,status,score,far_fraction,keyframe\n";
  for (const tracking::ScanLogEntry& e : r.scans) {
    io::append_real(out, e.t_s);
    out += std::string(",") + tracking::to_string(e.status);
    append_fields(out, {e.score, e.far_fraction});
    out += e.keyframe ? ",1\n" : ",0\n";
  }
  return out;
}

std::string slips_csv(const tracking::TrackResult& r) {
  std::string out = "t_begin_s,t_end_s,wheel_distance_m\n";
  for (const tracking::SlipInterval& s : r.slips) {
    io::append_real(out, s.t_begin_s);
    append_fields(out, {s.t_end_s, s.wheel_distance_m});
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
    append_fields(out, {p.pose.pose.x(), p.pose.pose.y(), p.pose.pose.yaw()});
    out += "," + (p.previous_tag ? std::to_string(p.previous_tag->value) : std::string());
    append_fields(out, {p.displacement.x(), p.displacement.y(), p.displacement.z(),
                        p.displacement_cov(0, 0), p.displacement_cov(0, 1),
                        p.displacement_cov(1, 1)});
    out += '\n';
  }
  return out;
}

void render_map(const std::filesystem::path& path, const Run& run, const Trajectory& tracked,
                const Trajectory& odometry, double max_range_m) {
  mapping::MapBuildConfig map_config;
  map_config.max_range_m = max_range_m;
  const mapping::BuiltMap map = mapping::build_map(
      run.scans, tracked, run.info.robot_description.T_robot_laser, map_config);
  viz::MapScene scene;
  scene.title = "rfidslam track: local map from the tracked poses";
  scene.background = viz::occupancy_background(map.grid.to_ros());
  scene.trajectories.push_back(
      viz::trajectory_polyline("dead reckoning", odometry, viz::rgb(200, 60, 40)));
  if (!run.truth.empty()) {
    scene.trajectories.push_back(
        viz::trajectory_polyline("ground truth", to_trajectory(run.truth), viz::rgb(40, 160, 60)));
  }
  scene.trajectories.push_back(
      viz::trajectory_polyline("tracked", tracked, viz::rgb(30, 90, 220)));
  viz::render_map(scene, path);
}

}  // namespace

std::optional<tracking::SlipModel> read_slip_model(const std::string& path) {
  if (path.empty()) return std::nullopt;
  return tracking::slip_model_from_text(io::read_text_file(path), path);
}

std::optional<sim::RobotConfig> simulated_robot(const Run& run) {
  const auto it = run.info.parameters.find("robot_config");
  if (it == run.info.parameters.end()) return std::nullopt;
  return io::parse_robot_config(it->second, "run.yaml robot_config");
}

tracking::TrackerConfig default_tracker_config(const Run& run, bool robot_noise) {
  tracking::TrackerConfig config;
  if (robot_noise) {
    if (const std::optional<sim::RobotConfig> robot = simulated_robot(run)) {
      config = with_robot_motion_noise(config, *robot);
    }
  }
  if (!run.truth.empty()) {
    config.start_pose = run.truth.front().pose;
  } else if (run.wheel_ticks.size() < 2 && !run.odometry.empty()) {
    config.start_pose = run.odometry.front().pose;
  }
  if (run.wheel_ticks.size() < 2 && run.odometry.size() >= 2) {
    const double median_step = median_odometry_step_m(run);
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

io::Metrics track_metrics(const std::string& input, const Run& run,
                          const tracking::TrackResult& result,
                          const tracking::TrackerConfig& config, double seconds) {
  using tracking::ScanStatus;
  io::Metrics m("rfidslam track");
  m.input("run", input)
      .input("scan_matching", config.use_scan_matching)
      .input("slip_detector", config.use_slip_detector);
  m.count("poses", result.poses.size()).count("scans", result.scans.size());
  for (ScanStatus s : {ScanStatus::kMatched, ScanStatus::kMapStarted, ScanStatus::kSkippedFar,
                       ScanStatus::kRejected}) {
    m.count(std::string("scans_") + tracking::to_string(s), result.count(s));
  }
  m.count("slip_intervals", result.slips.size())
      .count("tag_passages", result.tag_passages.size());
  m.timing("total", seconds);
  m.results()["odometry_source"] = result.odometry_source;
  m.results()["orientation_source"] = result.orientation_source;
  if (!run.truth.empty()) {
    add_truth_errors(m, "", tracked_trajectory(result), run);
    add_truth_errors(m, "dead_reckoning_", dead_reckoning_trajectory(result), run);
    m.results()["nees"] = nees_json(result, run);
  }
  return m;
}

void add_relation_metrics(io::Metrics& metrics, const std::filesystem::path& relations,
                          double gap_s, const Run& run, const tracking::TrackResult& result) {
  const auto origin_it = run.info.parameters.find(std::string(io::kTimeOriginKey));
  const double origin =
      origin_it == run.info.parameters.end() ? 0.0 : std::stod(origin_it->second);
  std::vector<eval::Relation> shifted;
  for (const io::LogRelation& r : io::read_relations(relations)) {
    shifted.push_back({r.t1_s - origin, r.t2_s - origin, r.T_1_2});
  }
  metrics.input("relations", relations.string()).input("relation_gap_s", gap_s);
  const std::pair<std::string, Trajectory> estimates[] = {
      {"", tracked_trajectory(result)}, {"dead_reckoning_", dead_reckoning_trajectory(result)}};
  for (const auto& [prefix, trajectory] : estimates) {
    const eval::RelationErrorResult e = eval::relation_error(trajectory, shifted, gap_s);
    metrics.error(prefix + "relation_translation_m", e.translation_m);
    metrics.error(prefix + "relation_rotation_deg", e.rotation_deg);
    metrics.count(prefix + "relations_skipped", e.skipped);
  }
}

nlohmann::ordered_json tracker_config_json(const tracking::TrackerConfig& c) {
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
          {"motion",
           {{"sigma_d_m_per_sqrt_m", n.sigma_d_m_per_sqrt_m},
            {"sigma_lateral_m_per_sqrt_m", n.sigma_lateral_m_per_sqrt_m},
            {"sigma_alpha_rad_per_sqrt_m", n.sigma_alpha_rad_per_sqrt_m},
            {"sigma_alpha_rad_per_sqrt_rad", n.sigma_alpha_rad_per_sqrt_rad},
            {"sigma_imu_rad_per_sqrt_s", n.sigma_imu_rad_per_sqrt_s},
            {"slip_sigma_m_per_sqrt_m", n.slip_sigma_m_per_sqrt_m},
            {"imu_yaw_white_rad", n.imu_yaw_white_rad}}},
          {"scan_matcher",
           {{"resolution_m", s.resolution_m},
            {"likelihood_sigma_m", s.likelihood_sigma_m},
            {"window_keyframes", s.window_keyframes},
            {"keyframe_distance_m", s.keyframe_distance_m},
            {"keyframe_angle_rad", s.keyframe_angle_rad},
            {"search_linear_m", s.search_linear_m},
            {"search_angular_rad", s.search_angular_rad},
            {"max_far_fraction", s.max_far_fraction},
            {"max_point_range_m", s.max_point_range_m},
            {"min_score", s.min_score},
            {"covariance_scale", s.covariance_scale},
            {"normal_angle_limit_rad", s.normal_angle_limit_rad}}}};
}

void write_track_outputs(const std::filesystem::path& out_dir, const Run& run,
                         const tracking::TrackResult& result,
                         const tracking::TrackerConfig& config, const io::Metrics& metrics,
                         double map_range_m) {
  const Trajectory tracked = tracked_trajectory(result);
  const Trajectory odometry = dead_reckoning_trajectory(result);
  io::write_tum(out_dir / "trajectory.tum", tracked);
  io::write_tum(out_dir / "odometry.tum", odometry);
  io::write_file_atomic(out_dir / "covariances.csv", covariances_csv(result));
  io::write_file_atomic(out_dir / "scans.csv", scans_csv(result));
  io::write_file_atomic(out_dir / "slip_log.csv", slips_csv(result));
  io::write_file_atomic(out_dir / "tag_passages.csv", passages_csv(result));
  metrics.write(out_dir / "metrics.json");
  io::write_json(out_dir / "config.json", tracker_config_json(config));
  if (!run.scans.empty()) render_map(out_dir / "map.png", run, tracked, odometry, map_range_m);
}

}  // namespace rfidslam::experiments
