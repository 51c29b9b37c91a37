// The Vorst & Zell pipeline on one run, as a list of steps (DESIGN "Vorst 2010" 1-9).
#include "rfidslam/fingerprints/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Cholesky>

#include "rfidslam/fingerprints/reduced_graph.hpp"
#include "rfidslam/graph/edge_errors.hpp"
#include "rfidslam/graph/initialization.hpp"
#include "rfidslam/graph/robust_kernel.hpp"

namespace rfidslam::fingerprints {
namespace {

using Clock = std::chrono::steady_clock;

/// Wall clock and process CPU time (all threads) since construction or the last lap.
class Stopwatch {
 public:
  /// Adds the time since the last lap to `wall` and `cpu` and restarts.
  void lap(double& wall, double& cpu) {
    const auto now = Clock::now();
    const std::clock_t now_cpu = std::clock();
    wall += std::chrono::duration<double>(now - wall_).count();
    cpu += double(now_cpu - cpu_) / CLOCKS_PER_SEC;
    wall_ = now;
    cpu_ = now_cpu;
  }

 private:
  Clock::time_point wall_ = Clock::now();
  std::clock_t cpu_ = std::clock();
};

/// Fingerprints with no tag on any antenna (distinct_tags 0, without forming the tag set:
/// session 8, this serial pass sorted every fingerprint's ids).
std::size_t count_empty(const std::vector<Fingerprint>& raw) {
  return static_cast<std::size_t>(std::count_if(raw.begin(), raw.end(), has_no_entry));
}

/// Loop closures for the screened candidates, with the covariance of their posterior's bin.
std::vector<LoopClosure> to_loop_closures(const std::vector<LoopCandidate>& screened,
                                          const CovarianceTable& table) {
  std::vector<LoopClosure> out;
  out.reserve(screened.size());
  for (const LoopCandidate& c : screened) {
    out.push_back({c, table.lookup(c.posterior).relative.cov});
  }
  return out;
}

}  // namespace

Mat3 symmetric_inverse(const Mat3& m) {
  const Mat3 inverse = m.ldlt().solve(Mat3::Identity());
  return 0.5 * (inverse + inverse.transpose());
}

double StepTimes::total() const {
  return fingerprints_s + training_s + model_s + candidates_s + classify_s + screen_s +
         optimize_s;
}

Cov3 odometry_covariance(const Pose2& delta, const FingerprintConfig& config) {
  const double d = delta.translation().norm();
  const double a = std::abs(delta.yaw());
  const double s_xy = std::max(config.odometry_min_sigma_xy_m,
                               config.odometry_sigma_xy_per_sqrt_m * std::sqrt(d));
  const double var_yaw = config.odometry_sigma_yaw_per_sqrt_m * config.odometry_sigma_yaw_per_sqrt_m * d +
                         config.odometry_sigma_yaw_per_sqrt_rad *
                             config.odometry_sigma_yaw_per_sqrt_rad * a;
  const double s_yaw = std::max(config.odometry_min_sigma_yaw_rad, std::sqrt(var_yaw));
  return Vec3(s_xy * s_xy, s_xy * s_xy, s_yaw * s_yaw).asDiagonal();
}

ObservationModel fit_model(TrainingSet training, const FingerprintConfig& config) {
  ObservationModel model;
  model.training = std::move(training);
  if (model.training.positives() == 0) return model;
  model.classifier.emplace(model.training.features, model.training.positive, config.k);
  model.table = CovarianceTable(model.training, *model.classifier, config);
  return model;
}

ObservationModel train_model(const std::vector<Fingerprint>& combined,
                             const FingerprintConfig& config) {
  return fit_model(make_training_set(combined, config), config);
}

graph::PoseGraph build_pose_graph(const std::vector<Fingerprint>& combined,
                                  const std::vector<LoopClosure>& loops,
                                  const FingerprintConfig& config) {
  graph::PoseGraph g;
  for (std::size_t k = 0; k < combined.size(); ++k) {
    g.add_pose({.id = VertexId{std::int64_t(k)}, .pose = combined[k].odometry.pose,
                .fixed = k == 0});
  }
  for (std::size_t k = 0; k + 1 < combined.size(); ++k) {
    g.add_edge(odometry_edge(
        k, combined[k].odometry.pose.between(combined[k + 1].odometry.pose), config));
  }
  for (const LoopClosure& loop : loops) g.add_edge(loop_edge(loop));
  return g;
}

std::vector<std::size_t> keyframes(const std::vector<Fingerprint>& combined,
                                   const FingerprintConfig& config) {
  std::vector<std::size_t> keys;
  if (combined.empty()) return keys;
  keys.push_back(0);
  double last = combined.front().odometry.travel_m;
  for (std::size_t k = 1; k < combined.size(); ++k) {
    if (combined[k].odometry.travel_m - last >= config.graph_keyframe_spacing_m) {
      keys.push_back(k);
      last = combined[k].odometry.travel_m;
    }
  }
  if (keys.back() != combined.size() - 1) keys.push_back(combined.size() - 1);
  return keys;
}

std::size_t nearest_keyframe(const std::vector<Fingerprint>& combined,
                             const std::vector<std::size_t>& keys, std::size_t k) {
  const auto after = std::lower_bound(keys.begin(), keys.end(), k);
  if (after == keys.begin()) return keys.front();
  if (after == keys.end()) return keys.back();
  const std::size_t b = *after;
  const std::size_t a = *(after - 1);
  const double d = combined[k].odometry.travel_m;
  return d - combined[a].odometry.travel_m <= combined[b].odometry.travel_m - d ? a : b;
}

namespace {

/// Sum of the per-step motion-model covariances between fingerprints a and b (either order).
Cov3 composed_odometry_covariance(const std::vector<Fingerprint>& combined, std::size_t a,
                                  std::size_t b, const FingerprintConfig& config) {
  Cov3 cov = Cov3::Zero();
  for (std::size_t k = std::min(a, b); k < std::max(a, b); ++k) {
    cov += odometry_covariance(combined[k].odometry.pose.between(combined[k + 1].odometry.pose),
                               config);
  }
  return cov;
}

}  // namespace

graph::PoseEdge keyframe_loop_edge(const std::vector<Fingerprint>& combined,
                                   const std::vector<std::size_t>& keys, const LoopClosure& loop,
                                   const FingerprintConfig& config) {
  const std::size_t i = loop.candidate.i;
  const std::size_t j = loop.candidate.j;
  const std::size_t a = nearest_keyframe(combined, keys, i);
  const std::size_t b = nearest_keyframe(combined, keys, j);
  // T_j^-1 T_i = I with T_i = T_a o_i and T_j = T_b o_j (odometric offsets): T_b^-1 T_a = o_j o_i^-1.
  const Pose2 o_i = combined[a].odometry.pose.between(combined[i].odometry.pose);
  const Pose2 o_j = combined[b].odometry.pose.between(combined[j].odometry.pose);
  const Cov3 cov = loop.covariance + composed_odometry_covariance(combined, a, i, config) +
                   composed_odometry_covariance(combined, b, j, config);
  return {.from = VertexId{std::int64_t(b)},
          .to = VertexId{std::int64_t(a)},
          .measurement = o_j * o_i.inverse(),
          .information = symmetric_inverse(cov)};
}

graph::PoseGraph build_keyframe_graph(const std::vector<Fingerprint>& combined,
                                      const std::vector<LoopClosure>& loops,
                                      const std::vector<std::size_t>& keys,
                                      const FingerprintConfig& config) {
  graph::PoseGraph g;
  for (std::size_t n = 0; n < keys.size(); ++n) {
    g.add_pose({.id = VertexId{std::int64_t(keys[n])},
                .pose = combined.at(keys[n]).odometry.pose,
                .fixed = n == 0});
  }
  for (std::size_t n = 0; n + 1 < keys.size(); ++n) {
    g.add_edge({.from = VertexId{std::int64_t(keys[n])},
                .to = VertexId{std::int64_t(keys[n + 1])},
                .measurement = combined[keys[n]].odometry.pose.between(
                    combined[keys[n + 1]].odometry.pose),
                .information = symmetric_inverse(
                    composed_odometry_covariance(combined, keys[n], keys[n + 1], config))});
  }
  for (const LoopClosure& loop : loops) g.add_edge(keyframe_loop_edge(combined, keys, loop, config));
  return g;
}

std::vector<Pose2> interpolate_keyframes(const std::vector<Fingerprint>& combined,
                                         const graph::PoseGraph& graph,
                                         const std::vector<std::size_t>& keys) {
  std::vector<Pose2> out(combined.size());
  // World-frame correction at each keyframe: T_opt = C * T_odo.
  std::vector<Pose2> correction(keys.size());
  for (std::size_t n = 0; n < keys.size(); ++n) {
    correction[n] = graph.pose(VertexId{std::int64_t(keys[n])}).pose *
                    combined[keys[n]].odometry.pose.inverse();
  }
  for (std::size_t n = 0; n < keys.size(); ++n) {
    out[keys[n]] = graph.pose(VertexId{std::int64_t(keys[n])}).pose;
    if (n + 1 == keys.size()) break;
    const Pose2& ca = correction[n];
    const Pose2& cb = correction[n + 1];
    const double da = combined[keys[n]].odometry.travel_m;
    const double span = combined[keys[n + 1]].odometry.travel_m - da;
    const double dyaw = wrap_angle(cb.yaw() - ca.yaw());
    for (std::size_t k = keys[n] + 1; k < keys[n + 1]; ++k) {
      const double u = span > 0.0 ? (combined[k].odometry.travel_m - da) / span
                                  : double(k - keys[n]) / double(keys[n + 1] - keys[n]);
      const Pose2 c((1.0 - u) * ca.translation() + u * cb.translation(), ca.yaw() + u * dyaw);
      out[k] = c * combined[k].odometry.pose;
    }
  }
  return out;
}

graph::PoseEdge odometry_edge(std::size_t k, const Pose2& delta, const FingerprintConfig& config) {
  return {.from = VertexId{std::int64_t(k)},
          .to = VertexId{std::int64_t(k + 1)},
          .measurement = delta,
          .information = symmetric_inverse(odometry_covariance(delta, config))};
}

graph::PoseEdge loop_edge(const LoopClosure& loop) {  // Sect. IV-C.3: expected relative pose 0
  return {.from = VertexId{std::int64_t(loop.candidate.j)},
          .to = VertexId{std::int64_t(loop.candidate.i)},
          .measurement = Pose2::identity(),
          .information = symmetric_inverse(loop.covariance)};
}

namespace {

/// Steps 3-7 on p.combined (set, with antennas and empty_inquiries).
PreparedRun prepare_combined(PreparedRun p, const FingerprintConfig& config, Stopwatch& watch) {
  if (p.empty_inquiries == p.combined.size()) {
    p.notes.push_back("no inquiry detected any tag: no loop closures can be inferred");
    return p;
  }
  if (p.empty_inquiries > 0) {
    p.notes.push_back(std::to_string(p.empty_inquiries) + " of " +
                      std::to_string(p.combined.size()) + " inquiries detected no tag");
  }

  TrainingSet training = make_training_set(p.combined, config);
  watch.lap(p.times.training_s, p.cpu_times.training_s);
  p.model = fit_model(std::move(training), config);
  watch.lap(p.times.model_s, p.cpu_times.model_s);
  if (!p.model.classifier) {
    p.notes.push_back("no LC+ training pairs: no loop closures can be inferred");
    return p;
  }

  const auto pairs = candidate_pairs(p.combined, config);
  p.pairs_classified = pairs.size();
  watch.lap(p.times.candidates_s, p.cpu_times.candidates_s);

  FingerprintConfig lowest = config;
  lowest.posterior_threshold = 0.5;
  p.lc_positive = classify_pairs(p.combined, pairs,
                                 LoopModel{p.model.training.scaler, *p.model.classifier}, lowest);
  watch.lap(p.times.classify_s, p.cpu_times.classify_s);
  return p;
}

}  // namespace

PreparedRun prepare_run(const Run& run, const FingerprintConfig& config) {
  config.validate();
  Stopwatch watch;
  PreparedRun p;
  p.antennas = antenna_count(run);
  // The raw fingerprints only per block of inquiries (session 9; they were a third of the
  // memory at scale, formed for the whole run and freed once combined).
  CombinedRun combined = combine_run(run, p.antennas, odometry_at_inquiries(run), config);
  p.combined = std::move(combined.combined);
  p.empty_inquiries = combined.empty_inquiries;
  watch.lap(p.times.fingerprints_s, p.cpu_times.fingerprints_s);
  return prepare_combined(std::move(p), config, watch);
}

PreparedRun prepare_fingerprints(const std::vector<Fingerprint>& raw, std::size_t antennas,
                                 const FingerprintConfig& config) {
  config.validate();
  PreparedRun p;
  Stopwatch watch;
  p.antennas = antennas;
  p.empty_inquiries = count_empty(raw);
  p.combined = combine_fingerprints(raw, config);
  watch.lap(p.times.fingerprints_s, p.cpu_times.fingerprints_s);
  return prepare_combined(std::move(p), config, watch);
}

namespace {

/// A robust kernel judges each loop edge by its residual at the current estimate. From the
/// odometry, metres off after a long drift, every loop looks like an outlier: DCS (phi 1) on
/// the map world's tour 5 (odometry 2.03 m) held the graph at odometry and the chi2 check then
/// dropped 12 of 14 loops (1.79 m; 0.24 m without a kernel). So a kernel starts from the
/// least-squares solution, as GNC does by itself.
bool starts_from_least_squares(const graph::RobustKernel& kernel) {
  return kernel.type != graph::RobustKernelType::kNone &&
         kernel.type != graph::RobustKernelType::kGnc;
}

}  // namespace

graph::OptimizeResult optimize_loop_graph(graph::PoseGraph& graph,
                                          const FingerprintConfig& config) {
  if (starts_from_least_squares(config.optimizer.robust)) {
    graph::OptimizerConfig plain = config.optimizer;
    plain.robust.type = graph::RobustKernelType::kNone;
    graph::optimize(graph, plain);
  }
  return graph::optimize(graph, config.optimizer);
}

LoopVerdict judge_loop_edges(const graph::PoseGraph& graph,
                             const std::vector<std::size_t>& loop_edges,
                             const FingerprintConfig& config) {
  LoopVerdict verdict;
  std::vector<double> chi2(loop_edges.size());
  for (std::size_t l = 0; l < loop_edges.size(); ++l) {
    chi2[l] = graph::edge_chi2(graph, graph.pose_edges().at(loop_edges[l]));
  }
  if (config.loop_max_chi2 > 0.0 && !chi2.empty()) {
    const auto worst = std::max_element(chi2.begin(), chi2.end());
    if (*worst > config.loop_max_chi2) {
      verdict.rejected = static_cast<std::size_t>(worst - chi2.begin());
      return verdict;
    }
  }
  const graph::RobustKernel& kernel = config.optimizer.robust;
  if (kernel.type == graph::RobustKernelType::kNone || config.loop_min_kernel_weight <= 0.0) {
    return verdict;
  }
  for (std::size_t l = 0; l < chi2.size(); ++l) {
    if (graph::evaluate_kernel(kernel, chi2[l]).weight < config.loop_min_kernel_weight) {
      verdict.pruned.push_back(l);
    }
  }
  return verdict;
}

namespace {

/// Optimises a graph with loop edges (first orientation_first when set).
graph::OptimizeResult solve(graph::PoseGraph& graph, const FingerprintConfig& config) {
  if (config.graph_orientation_first) graph::initialize_orientation_first(graph);
  return optimize_loop_graph(graph, config);
}

/// r.graph (a keyframe graph with r.loop_closures' edges last) solved through its reduced graph:
/// the places optimised, every keyframe placed from them, then the whole graph relaxed.
void solve_reduced(const FingerprintConfig& config, FingerprintSlamResult& r) {
  const std::vector<KeyframePlace> places = assign_places(r.graph, r.loop_closures.size());
  graph::PoseGraph reduced = build_reduced_graph(r.graph, places);
  r.graph_places = reduced.poses().size();
  r.optimization = solve(reduced, config);
  place_keyframes(reduced, places, r.graph);
  relax_keyframes(r.graph, config.graph_relax_sweeps);
  if (config.graph_polish_iterations > 0) {
    FingerprintConfig polish = config;
    polish.optimizer.max_iterations = config.graph_polish_iterations;
    optimize_loop_graph(r.graph, polish);
  }
}

/// Builds and optimises the graph of r.loop_closures; then, while judge_loop_edges finds a loop
/// edge inconsistent (chi2 above config.loop_max_chi2: the worst, to r.rejected_loop_closures;
/// else kernel weight below config.loop_min_kernel_weight: all such, to
/// r.pruned_loop_closures), removes it and starts again from odometry (so the result does not
/// depend on the previous solution).
void optimize_with_consistent_loops(const PreparedRun& prepared, const FingerprintConfig& config,
                                    FingerprintSlamResult& r) {
  // The keyframes depend on travel only, not on the loop closures: chosen once.
  const std::vector<std::size_t> keys = config.graph_keyframe_spacing_m > 0.0
                                            ? keyframes(prepared.combined, config)
                                            : std::vector<std::size_t>{};
  for (;;) {
    if (config.graph_keyframe_spacing_m > 0.0) {
      r.graph = build_keyframe_graph(prepared.combined, r.loop_closures, keys, config);
    } else {
      r.graph = build_pose_graph(prepared.combined, r.loop_closures, config);
    }
    r.graph_places = r.graph.poses().size();
    if (!r.loop_closures.empty() && config.graph_reduced) {
      solve_reduced(config, r);
    } else if (!r.loop_closures.empty()) {
      r.optimization = solve(r.graph, config);
    }
    r.estimate.clear();
    if (config.graph_keyframe_spacing_m > 0.0) {
      r.estimate = interpolate_keyframes(prepared.combined, r.graph, keys);
    } else {
      for (const graph::PoseVertex& v : r.graph.poses()) r.estimate.push_back(v.pose);
    }
    if (r.loop_closures.empty()) return;
    // Both graphs add the loop edges last, in the order of r.loop_closures.
    std::vector<std::size_t> loop_edges(r.loop_closures.size());
    const std::size_t first_loop = r.graph.pose_edges().size() - loop_edges.size();
    for (std::size_t l = 0; l < loop_edges.size(); ++l) loop_edges[l] = first_loop + l;
    const LoopVerdict verdict = judge_loop_edges(r.graph, loop_edges, config);
    if (verdict.consistent()) return;
    if (verdict.rejected) {
      r.rejected_loop_closures.push_back(r.loop_closures[*verdict.rejected]);
      r.loop_closures.erase(r.loop_closures.begin() + std::ptrdiff_t(*verdict.rejected));
      continue;
    }
    for (const std::size_t l : verdict.pruned) r.pruned_loop_closures.push_back(r.loop_closures[l]);
    for (auto l = verdict.pruned.rbegin(); l != verdict.pruned.rend(); ++l) {
      r.loop_closures.erase(r.loop_closures.begin() + std::ptrdiff_t(*l));
    }
  }
}

}  // namespace

FingerprintSlamResult estimate(const PreparedRun& prepared, const FingerprintConfig& config) {
  config.validate();
  FingerprintSlamResult r;
  r.times = prepared.times;
  r.cpu_times = prepared.cpu_times;
  Stopwatch watch;
  for (const LoopCandidate& c : prepared.lc_positive) {
    if (c.posterior >= config.posterior_threshold) r.candidates.push_back(c);
  }
  const std::vector<LoopCandidate> screened = screen_candidates(
      supported_candidates(r.candidates, prepared.combined, config), prepared.combined, config);
  if (!screened.empty()) r.loop_closures = to_loop_closures(screened, prepared.model.table);
  watch.lap(r.times.screen_s, r.cpu_times.screen_s);

  optimize_with_consistent_loops(prepared, config, r);
  watch.lap(r.times.optimize_s, r.cpu_times.optimize_s);
  for (const Fingerprint& f : prepared.combined) {
    r.odometry.push_back(f.odometry.pose);
    r.times_s.push_back(f.odometry.t_s);
  }
  return r;
}

FingerprintSlamResult run_fingerprint_slam(const Run& run, const FingerprintConfig& config) {
  return estimate(prepare_run(run, config), config);
}

}  // namespace rfidslam::fingerprints
