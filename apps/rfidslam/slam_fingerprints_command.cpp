// `rfidslam slam fingerprints RUN --out OUT [--threshold P] [--search exhaustive|index]
// [--robust none|dcs|...] [--online]`: Vorst & Zell's trajectory estimation from UHF
// fingerprints on a run folder. Writes trajectory.tum, odometry.tum, graph.g2o,
// loop_closures.csv, tags.csv, metrics.json (errors when the run has ground truth) and
// trajectory.png, all into OUT at once.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "command.hpp"
#include "rfidslam/experiments/fingerprint_evaluation.hpp"
#include "rfidslam/fingerprints/online.hpp"
#include "rfidslam/fingerprints/pipeline.hpp"
#include "rfidslam/fingerprints/tag_mapping.hpp"
#include "rfidslam/io/atomic_file.hpp"
#include "rfidslam/io/graph_io.hpp"
#include "rfidslam/io/run_io.hpp"
#include "rfidslam/io/tum_io.hpp"
#include "rfidslam/viz/map_render.hpp"
#include "rfidslam/viz/map_scene.hpp"

namespace rfidslam::app {
namespace {

namespace fp = rfidslam::fingerprints;
namespace ex = rfidslam::experiments;

struct FingerprintArgs {
  std::string run;
  std::string out;
  double threshold = 0.8;
  std::string search = "exhaustive";
  std::string robust = "none";
  double robust_delta = 1.0;
  bool online = false;
};

fp::FingerprintConfig make_config(const FingerprintArgs& a) {
  fp::FingerprintConfig c;
  c.posterior_threshold = a.threshold;
  c.search = a.search == "index" ? fp::CandidateSearch::kInvertedIndex
                                 : fp::CandidateSearch::kExhaustive;
  c.optimizer.robust = {graph::parse_robust_kernel(a.robust), a.robust_delta, true};
  c.validate();
  return c;
}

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

std::string loops_csv(const fp::FingerprintSlamResult& r, const ex::FingerprintMetrics* m) {
  std::ostringstream out;
  out.precision(17);
  out << "i,j,t_i_s,t_j_s,posterior,sigma_x_m,sigma_y_m,sigma_yaw_rad"
      << (m ? ",true_distance_m,true_rotation_rad,false\n" : "\n");
  for (std::size_t k = 0; k < r.loop_closures.size(); ++k) {
    const fp::LoopClosure& l = r.loop_closures[k];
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

std::string tags_csv(const std::vector<fp::TagEstimate>& tags) {
  std::ostringstream out;
  out.precision(17);
  out << "tag,x_m,y_m,detections,reads\n";
  for (const fp::TagEstimate& t : tags) {
    out << t.tag.value << ',' << t.position.x() << ',' << t.position.y() << ',' << t.detections
        << ',' << t.reads << '\n';
  }
  return out.str();
}

nlohmann::json metrics_json(const fp::FingerprintSlamResult& r, const fp::PreparedRun& p,
                            const ex::FingerprintMetrics* m) {
  nlohmann::json j = {{"inquiries", r.estimate.size()},
                      {"antennas", p.antennas},
                      {"empty_inquiries", p.empty_inquiries},
                      {"training_vectors", p.model.training.size()},
                      {"training_positives", p.model.training.positives()},
                      {"pairs_classified", p.pairs_classified},
                      {"candidates", r.candidates.size()},
                      {"loop_closures", r.loop_closures.size()},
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

nlohmann::json online_json(const fp::OnlineReport& o) {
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
                      {"final_equals_batch", o.same_loop_closures},
                      {"final_max_difference_to_batch_m", o.max_difference_to_batch_m}};
  return j;
}

void draw(const fp::FingerprintSlamResult& r, const Run& run, const ex::FingerprintMetrics* m,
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

void run_fingerprints(const FingerprintArgs& args) {
  const fp::FingerprintConfig config = make_config(args);
  const Run run = io::read_run(args.run);
  const fp::PreparedRun prepared = fp::prepare_run(run, config);
  const fp::FingerprintSlamResult r = fp::estimate(prepared, config);
  const auto odometry = fp::odometry_at_inquiries(run);
  const auto raw = fp::make_fingerprints(run, prepared.antennas, odometry);
  const auto tags = fp::map_tags(raw, r.estimate, run.info.robot_description.T_robot_uhf_antennas, config);
  std::optional<ex::FingerprintMetrics> metrics;
  if (!run.truth.empty()) metrics = ex::evaluate_against_truth(r, run, tags);
  const ex::FingerprintMetrics* m = metrics ? &*metrics : nullptr;
  nlohmann::json j = metrics_json(r, prepared, m);
  if (args.online) j["online"] = online_json(fp::run_online(run, config, r));
  io::AtomicDirectory out(args.out);
  io::write_tum(out.path() / "trajectory.tum", stamped(r.times_s, r.estimate));
  io::write_tum(out.path() / "odometry.tum", stamped(r.times_s, r.odometry));
  io::write_graph(out.path() / "graph.g2o", r.graph);
  io::write_file_atomic(out.path() / "loop_closures.csv", loops_csv(r, m));
  io::write_file_atomic(out.path() / "tags.csv", tags_csv(tags));
  io::write_json(out.path() / "metrics.json", j);
  draw(r, run, m, out.path() / "trajectory.png");
  out.commit();
  std::cout << j.dump() << '\n';
}

void add_fingerprints_command(CLI::App& slam) {
  CLI::App* cmd = slam.add_subcommand(
      "fingerprints", "Trajectory from UHF RFID fingerprints and odometry (Vorst & Zell 2010)");
  auto a = std::make_shared<FingerprintArgs>();
  cmd->add_option("run", a->run, "run folder")->required();
  cmd->add_option("--out", a->out, "output folder")->required();
  cmd->add_option("--threshold", a->threshold, "posterior threshold theta_p in [0.5, 1]");
  cmd->add_option("--search", a->search, "loop candidates: exhaustive (paper) or index")
      ->check(CLI::IsMember({"exhaustive", "index"}));
  cmd->add_option("--robust", a->robust, "kernel on loop edges: none (paper), huber, cauchy, dcs")
      ->check(CLI::IsMember({"none", "huber", "cauchy", "dcs"}));
  cmd->add_option("--robust-delta", a->robust_delta, "kernel width (DCS: phi)");
  cmd->add_flag("--online", a->online, "also run online; report latency and batch agreement");
  cmd->callback([a] { run_fingerprints(*a); });
}

RFIDSLAM_REGISTER_COMMAND("slam", add_fingerprints_command);

}  // namespace
}  // namespace rfidslam::app
