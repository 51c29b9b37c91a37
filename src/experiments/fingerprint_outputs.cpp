#include "rfidslam/experiments/fingerprint_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "rfidslam/io/atomic_file.hpp"
#include "rfidslam/io/graph_io.hpp"
#include "rfidslam/io/tum_io.hpp"
#include "rfidslam/tracking/tracker.hpp"
#include "rfidslam/viz/map_render.hpp"
#include "rfidslam/viz/map_scene.hpp"

namespace rfidslam::experiments {
namespace {

std::vector<StampedPose> stamped(const std::vector<double>& t, const std::vector<Pose2>& poses,
                                 const Pose2& T = Pose2()) {
  std::vector<StampedPose> out;
  for (std::size_t k = 0; k < poses.size(); ++k) out.push_back({t[k], T * poses[k]});
  return out;
}

nlohmann::json stats_json(const eval::ErrorStats& s) {
  return {{"mean", s.mean}, {"std", s.std}, {"median", s.median}, {"max", s.max},
          {"rmse", s.rmse}, {"count", s.count}};
}

std::string loops_csv(const fingerprints::FingerprintSlamResult& r, const FingerprintMetrics* m) {
  std::ostringstream out;
  out.precision(17);
  out << "i,j,t_i_s,t_j_s,posterior,sigma_x_m,sigma_y_m,sigma_yaw_rad"
      << (m ? ",true_distance_m,true_rotation_rad,false\n" : "\n");
  for (std::size_t k = 0; k < r.loop_closures.size(); ++k) {
    const fingerprints::LoopClosure& l = r.loop_closures[k];
    out << l.candidate.i << ',' << l.candidate.j << ',' << r.times_s[l.candidate.i] << ','
        << r.times_s[l.candidate.j] << ',' << l.candidate.posterior << ','
        << std::sqrt(l.covariance(0, 0)) << ',' << std::sqrt(l.covariance(1, 1)) << ','
        << std::sqrt(l.covariance(2, 2));
    if (m) {
      out << ',' << m->loops[k].translation_m << ',' << m->loops[k].rotation_rad << ','
          << (m->loops[k].is_false ? 1 : 0);
    }
    out << '\n';
  }
  return out.str();
}

std::string tags_csv(const std::vector<fingerprints::TagEstimate>& tags) {
  std::ostringstream out;
  out.precision(17);
  out << "tag,x_m,y_m,detections,reads\n";
  for (const fingerprints::TagEstimate& t : tags) {
    out << t.tag.value << ',' << t.position.x() << ',' << t.position.y() << ',' << t.detections
        << ',' << t.reads << '\n';
  }
  return out.str();
}

nlohmann::json metrics_json(const fingerprints::FingerprintSlamResult& r,
                            const fingerprints::PreparedRun& p, const FingerprintMetrics* m) {
  nlohmann::json j = {{"inquiries", r.estimate.size()},
                      {"antennas", p.antennas},
                      {"empty_inquiries", p.empty_inquiries},
                      {"training_vectors", p.model.training.size()},
                      {"training_positives", p.model.training.positives()},
                      {"pairs_classified", p.pairs_classified},
                      {"candidates", r.candidates.size()},
                      {"loop_closures", r.loop_closures.size()},
                      {"rejected_loop_closures", r.rejected_loop_closures.size()},
                      {"pruned_loop_closures", r.pruned_loop_closures.size()},
                      {"optimizer_status", graph::to_string(r.optimization.status)},
                      {"seconds", r.times.total()},
                      {"notes", p.notes}};
  if (m) {
    j["estimate_error_m"] = stats_json(m->estimate_m);
    j["odometry_error_m"] = stats_json(m->odometry_m);
    j["estimate_heading_error_deg"] = stats_json(m->estimate_heading_deg);
    j["false_loop_closures"] = m->false_loops;
    j["loop_closure_error_m"] = m->loop_translation_mean_m;
    j["loop_closure_error_deg"] = m->loop_rotation_mean_deg;
    j["tag_error_m"] = stats_json(m->tags_m);
  }
  return j;
}

nlohmann::json online_json(const fingerprints::OnlineReport& o) {
  std::vector<double> sorted = o.latency_s;
  std::sort(sorted.begin(), sorted.end());
  const auto at = [&](double q) { return sorted[std::size_t(q * double(sorted.size() - 1))]; };
  double sum = 0.0;
  for (const double s : sorted) sum += s;
  nlohmann::json j = {{"latency_mean_s", sum / double(sorted.size())},
                      {"latency_median_s", at(0.5)},
                      {"latency_p95_s", at(0.95)},
                      {"latency_max_s", sorted.back()},
                      {"loop_closures_while_running", o.online_loop_closures},
                      {"loop_closures_removed_while_running", o.online_removed_loop_closures},
                      {"loop_closures_while_running_in_batch", o.online_in_batch},
                      {"final_equals_batch", o.same_loop_closures},
                      {"final_max_difference_to_batch_m", o.max_difference_to_batch_m}};
  return j;
}

void draw(const fingerprints::FingerprintSlamResult& r, const Run& run, const FingerprintMetrics* m,
          const std::filesystem::path& png) {
  viz::MapScene scene;
  scene.title = "UHF fingerprint SLAM (Vorst & Zell 2010)";
  const Pose2 T_est = m ? m->T_truth_estimate : Pose2();
  const Pose2 T_odo = m ? m->T_truth_odometry : Pose2();
  scene.trajectories.push_back(viz::trajectory_polyline("odometry", stamped(r.times_s, r.odometry, T_odo), viz::rgb(214, 39, 40)));
  scene.trajectories.push_back(viz::trajectory_polyline("estimate", stamped(r.times_s, r.estimate, T_est), viz::rgb(31, 119, 180)));
  if (m) {
    std::vector<StampedPose> truth;
    for (const TruthState& t : run.truth) truth.push_back({t.t_s, t.pose});
    scene.trajectories.push_back(viz::trajectory_polyline("ground truth", truth, viz::rgb(44, 160, 44)));
  }
  viz::render_map(scene, png);
}

}  // namespace

Run with_imu_heading(const Run& run) {
  if (run.imu.empty() || (run.odometry.empty() && run.wheel_ticks.empty())) return run;
  tracking::TrackerConfig tracker;
  tracker.use_scan_matching = false;
  tracker.use_slip_detector = false;
  tracker.use_imu = true;
  tracker.heading_from_imu = true;
  if (!run.odometry.empty()) tracker.start_pose = run.odometry.front().pose;
  const tracking::TrackResult track = tracking::track(run, tracker);
  Run out = run;
  out.odometry.clear();
  for (const tracking::TrackedPose& p : track.poses) out.odometry.push_back({p.t_s, p.estimate.pose});
  return out;
}

FingerprintOutcome run_fingerprint_outcome(const Run& logged,
                                           const fingerprints::FingerprintConfig& config,
                                           bool online) {
  FingerprintOutcome o;
  const Run run = with_imu_heading(logged);
  o.imu_heading = !logged.imu.empty() && !run.odometry.empty();
  o.prepared = fingerprints::prepare_run(run, config);
  o.result = fingerprints::estimate(o.prepared, config);
  const auto odometry = fingerprints::odometry_at_inquiries(run);
  const auto raw = fingerprints::make_fingerprints(run, o.prepared.antennas, odometry);
  o.tags = fingerprints::map_tags(raw, o.result.estimate,
                                  run.info.robot_description.T_robot_uhf_antennas, config);
  if (!run.truth.empty()) o.metrics = evaluate_against_truth(o.result, run, o.tags);
  if (online) o.online = fingerprints::run_online(run, config, o.result);
  return o;
}

nlohmann::json fingerprint_metrics(const FingerprintOutcome& o) {
  nlohmann::json j = metrics_json(o.result, o.prepared, o.metrics ? &*o.metrics : nullptr);
  if (o.online) j["online"] = online_json(*o.online);
  j["odometry_heading"] = o.imu_heading ? "imu" : "wheels";
  return j;
}

void write_fingerprint_outputs(const std::filesystem::path& dir, const Run& run,
                               const FingerprintOutcome& o) {
  const fingerprints::FingerprintSlamResult& r = o.result;
  const FingerprintMetrics* m = o.metrics ? &*o.metrics : nullptr;
  io::AtomicDirectory out(dir);
  io::write_tum(out.path() / "trajectory.tum", stamped(r.times_s, r.estimate));
  io::write_tum(out.path() / "odometry.tum", stamped(r.times_s, r.odometry));
  io::write_graph(out.path() / "graph.g2o", r.graph);
  io::write_file_atomic(out.path() / "loop_closures.csv", loops_csv(r, m));
  io::write_file_atomic(out.path() / "tags.csv", tags_csv(o.tags));
  io::write_json(out.path() / "metrics.json", fingerprint_metrics(o));
  draw(r, run, m, out.path() / "trajectory.png");
  out.commit();
}

}  // namespace rfidslam::experiments
