// Online fingerprint SLAM: one inquiry at a time (see online.hpp).
#include "rfidslam/fingerprints/online.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace rfidslam::fingerprints {
namespace {

using Clock = std::chrono::steady_clock;

/// A single-inquiry run, so that make_fingerprints checks its antennas.
Fingerprint raw_fingerprint(const UhfInquiry& q, const OdometrySample& odometry,
                            std::size_t antennas, std::size_t index) {
  Run one;
  one.uhf_inquiries = {q};
  Fingerprint f = make_fingerprints(one, antennas, {odometry}).front();
  f.inquiry = index;
  return f;
}

/// First candidate whose outgoing node has travel >= d (candidates sorted by i).
std::size_t first_at_or_after(const std::vector<LoopCandidate>& c,
                              const std::vector<Fingerprint>& f, double d) {
  const auto it = std::lower_bound(c.begin(), c.end(), d, [&](const LoopCandidate& x, double v) {
    return f[x.i].odometry.travel_m < v;
  });
  return static_cast<std::size_t>(it - c.begin());
}

}  // namespace

OnlineFingerprintSlam::OnlineFingerprintSlam(const FingerprintConfig& config,
                                             std::size_t antennas)
    : config_(config), antennas_(antennas), index_(config.index_min_weight) {
  config_.validate();
  if (antennas == 0) throw std::invalid_argument("OnlineFingerprintSlam: antennas must be > 0");
}

OnlineFingerprintSlam::OnlineFingerprintSlam(const FingerprintConfig& config,
                                             std::size_t antennas, ObservationModel model)
    : OnlineFingerprintSlam(config, antennas) {
  if (!model.classifier) {
    throw std::invalid_argument("OnlineFingerprintSlam: the given model has no classifier");
  }
  model_ = std::move(model);
  learning_ = false;
}

OnlineStep OnlineFingerprintSlam::add(const UhfInquiry& inquiry, const OdometrySample& odometry) {
  const auto start = Clock::now();
  const std::size_t t = raw_.size();
  if (t > 0 && odometry.travel_m < raw_.back().odometry.travel_m) {
    throw std::invalid_argument("OnlineFingerprintSlam: travelled distance decreased");
  }
  raw_.push_back(raw_fingerprint(inquiry, odometry, antennas_, t));
  combined_.push_back(combine_one(raw_, t, config_));  // Eq. (2) uses only the past
  OnlineStep step{.index = t};
  if (learning_) {
    add_training_rows(t);
    step.training_rows = training_.size();
    const std::size_t fitted = rows_at_fit_;
    maybe_refit();
    step.refitted = rows_at_fit_ != fitted;
  }
  find_candidates(t, step);
  if (config_.search == CandidateSearch::kInvertedIndex && is_posted(t, config_)) {
    index_.add(t, combined_[t]);
  }
  extend_graph(t);
  settle_candidates(step);
  step.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return step;
}

void OnlineFingerprintSlam::add_training_rows(std::size_t t) {
  for (std::size_t i = t; i-- > 0;) {
    if (combined_[t].odometry.travel_m - combined_[i].odometry.travel_m >=
        config_.training_max_travel_m) {
      break;
    }
    append_pair(training_, combined_, i, t, config_);
  }
}

void OnlineFingerprintSlam::maybe_refit() {
  const std::size_t rows = training_.size();
  const bool first = rows_at_fit_ == 0 && rows >= 2 * config_.k;
  const bool grown = rows_at_fit_ > 0 && double(rows) >= config_.online_refit_growth * double(rows_at_fit_);
  if (!first && !grown) return;
  ObservationModel m = fit_model(scale_and_filter(training_, config_), config_);
  if (!m.classifier) return;  // no LC+ yet: keep waiting
  model_ = std::move(m);
  rows_at_fit_ = rows;
}

void OnlineFingerprintSlam::find_candidates(std::size_t t, OnlineStep& step) {
  if (!model_) return;
  const std::vector<std::size_t> partners = candidate_partners(combined_, t, index_, config_);
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (const std::size_t j : partners) pairs.emplace_back(t, j);
  step.pairs_classified = pairs.size();
  const LoopModel lm{model_->training.scaler, *model_->classifier};
  for (const LoopCandidate& c : classify_pairs(combined_, pairs, lm, config_)) {
    candidates_.push_back(c);
  }
}

void OnlineFingerprintSlam::settle_candidates(OnlineStep& step) {
  // A candidate's screening depends on the candidates within theta_w of its outgoing node and,
  // with sequence support, on their support, i.e. on the candidates within a further
  // support_max_offset_m: all known once the robot has travelled that far beyond it.
  const double w = config_.screening_window_m;
  const double s = config_.support_min > 0 ? config_.support_max_offset_m : 0.0;
  const double now = combined_.back().odometry.travel_m;
  const std::size_t end = first_at_or_after(candidates_, combined_, now - w - s);
  if (end <= settled_) return;
  const double d_first = combined_[candidates_[settled_].i].odometry.travel_m;
  const double d_last = combined_[candidates_[end - 1].i].odometry.travel_m;
  const auto at_or_after = [&](double d) { return first_at_or_after(candidates_, combined_, d); };
  const auto after = [&](double d) { return at_or_after(std::nextafter(d, 1e300)); };
  const std::vector<LoopCandidate> near(candidates_.begin() + std::ptrdiff_t(at_or_after(d_first - w - s)),
                                        candidates_.begin() + std::ptrdiff_t(after(d_last + w + s)));
  std::vector<LoopCandidate> window;  // supported, outgoing node within theta_w of the settled
  for (const LoopCandidate& c : supported_candidates(near, combined_, config_)) {
    const double d = combined_[c.i].odometry.travel_m;
    if (d >= d_first - w && d <= d_last + w) window.push_back(c);
  }
  const std::size_t i_first = candidates_[settled_].i;
  const std::size_t i_last = candidates_[end - 1].i;
  for (const LoopCandidate& c : screen_candidates(window, combined_, config_)) {
    if (c.i < i_first || c.i > i_last) continue;
    loops_.push_back({c, model_->table.lookup(c.posterior).relative.cov});
    loop_edges_.push_back(graph_.pose_edges().size());
    graph_.add_edge(loop_edge(loops_.back()));
    ++step.new_loop_closures;
  }
  settled_ = end;
  if (step.new_loop_closures > 0) optimize_consistent(step);
}

void OnlineFingerprintSlam::optimize_consistent(OnlineStep& step) {
  for (;;) {
    optimize_loop_graph(graph_, config_);
    step.optimized = true;
    const LoopVerdict verdict = judge_loop_edges(graph_, loop_edges_, config_);
    if (verdict.consistent()) return;
    std::vector<std::uint8_t> drop(loops_.size(), 0);
    if (verdict.rejected) drop[*verdict.rejected] = 1;
    for (const std::size_t l : verdict.pruned) drop[l] = 1;
    // The graph has no edge removal: rebuild it at the current estimate without those edges.
    std::vector<std::uint8_t> drop_edge(graph_.pose_edges().size(), 0);
    for (std::size_t l = 0; l < loops_.size(); ++l) drop_edge[loop_edges_[l]] = drop[l];
    graph::PoseGraph rebuilt;
    for (const graph::PoseVertex& v : graph_.poses()) rebuilt.add_pose(v);
    std::vector<std::size_t> new_index(drop_edge.size(), 0);
    for (std::size_t e = 0; e < drop_edge.size(); ++e) {
      if (drop_edge[e]) continue;
      new_index[e] = rebuilt.pose_edges().size();
      rebuilt.add_edge(graph_.pose_edges()[e]);
    }
    std::vector<LoopClosure> loops;
    std::vector<std::size_t> loop_edges;
    for (std::size_t l = 0; l < loops_.size(); ++l) {
      if (drop[l]) {
        removed_.push_back(loops_[l]);
        ++step.removed_loop_closures;
      } else {
        loops.push_back(loops_[l]);
        loop_edges.push_back(new_index[loop_edges_[l]]);
      }
    }
    graph_ = std::move(rebuilt);
    loops_ = std::move(loops);
    loop_edges_ = std::move(loop_edges);
  }
}

void OnlineFingerprintSlam::extend_graph(std::size_t t) {
  const Pose2& odo = combined_[t].odometry.pose;
  if (t == 0) {
    graph_.add_pose({.id = VertexId{0}, .pose = odo, .fixed = true});
    return;
  }
  const Pose2 delta = combined_[t - 1].odometry.pose.between(odo);
  const Pose2 initial = graph_.poses().back().pose * delta;
  graph_.add_pose({.id = VertexId{std::int64_t(t)}, .pose = initial, .fixed = false});
  graph_.add_edge(odometry_edge(t - 1, delta, config_));
}

std::vector<Pose2> OnlineFingerprintSlam::estimate() const {
  std::vector<Pose2> out;
  out.reserve(graph_.poses().size());
  for (const graph::PoseVertex& v : graph_.poses()) out.push_back(v.pose);
  return out;
}

FingerprintSlamResult OnlineFingerprintSlam::finish() const {
  return fingerprints::estimate(prepare_fingerprints(raw_, antennas_, config_), config_);
}

OnlineReport run_online(const Run& run, const FingerprintConfig& config,
                        const FingerprintSlamResult& batch) {
  const std::vector<OdometrySample> odometry = odometry_at_inquiries(run);
  OnlineFingerprintSlam online(config, antenna_count(run));
  OnlineReport report;
  for (std::size_t k = 0; k < run.uhf_inquiries.size(); ++k) {
    report.latency_s.push_back(online.add(run.uhf_inquiries[k], odometry[k]).seconds);
  }
  report.online_loop_closures = online.loop_closures().size();
  report.online_removed_loop_closures = online.removed_loop_closures().size();
  for (const LoopClosure& l : online.loop_closures()) {
    report.online_in_batch += std::any_of(batch.loop_closures.begin(), batch.loop_closures.end(),
                                          [&](const LoopClosure& b) { return b.candidate == l.candidate; });
  }
  report.online_estimate = online.estimate();
  const FingerprintSlamResult final_result = online.finish();
  if (final_result.estimate.size() != batch.estimate.size()) {
    throw std::invalid_argument("run_online: batch result is of another run");
  }
  for (std::size_t k = 0; k < batch.estimate.size(); ++k) {
    const double d =
        (final_result.estimate[k].translation() - batch.estimate[k].translation()).norm();
    report.max_difference_to_batch_m = std::max(report.max_difference_to_batch_m, d);
  }
  report.same_loop_closures = final_result.loop_closures.size() == batch.loop_closures.size();
  for (std::size_t k = 0; report.same_loop_closures && k < batch.loop_closures.size(); ++k) {
    report.same_loop_closures =
        final_result.loop_closures[k].candidate == batch.loop_closures[k].candidate;
  }
  return report;
}

}  // namespace rfidslam::fingerprints
