// Vorst & Zell's Tables I-III on simulated tours (see vorst.hpp).
#include "rfidslam/experiments/vorst.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "rfidslam/eval/error_stats.hpp"
#include "rfidslam/experiments/fingerprint_evaluation.hpp"
#include "rfidslam/fingerprints/pipeline.hpp"
#include "rfidslam/fingerprints/tag_mapping.hpp"
#include "rfidslam/graph/edge_errors.hpp"
#include "rfidslam/graph/robust_kernel.hpp"
#include "rfidslam/sim/robot_config.hpp"
#include "rfidslam/sim/simulation.hpp"
#include "rfidslam/sim/tour.hpp"
#include "rfidslam/world/generator.hpp"

namespace rfidslam::experiments {
namespace {

constexpr double kFullPowerDbm = 30.0;  // 1 W per antenna

/// The generated world and its tours, built once per (seed, area) and shared by all runs.
struct WorldAndTours {
  std::shared_ptr<const world::World> world;
  std::vector<sim::Tour> tours;
};

WorldAndTours world_and_tours(const VorstTourSpec& spec) {
  static std::mutex mutex;
  using Key = std::tuple<std::uint64_t, double, double, double>;
  static std::map<Key, WorldAndTours> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  if (spec.world)
    return {spec.world, sim::vorst_tours(*spec.world, spec.world_seed, {}, spec.wander)};
  const Key key{spec.world_seed, spec.free_area_m2, spec.wander.sigma_m, spec.wander.correlation_m};
  auto it = cache.find(key);
  if (it == cache.end()) {
    // The floor plan the vorst preset's odometry was calibrated on (no slip, no debris).
    world::FloorPlanConfig c = sim::vorst_floor_plan(spec.world_seed);
    c.free_area_m2 = spec.free_area_m2;
    auto w = std::make_shared<const world::World>(world::generate_floor_plan(c));
    WorldAndTours wt{w, sim::vorst_tours(*w, spec.world_seed, {}, spec.wander)};
    it = cache.emplace(key, std::move(wt)).first;
  }
  return it->second;
}

/// Mean and maximum number of distinct tags per inquiry.
std::pair<double, double> tags_per_inquiry(const Run& run) {
  double sum = 0.0;
  double most = 0.0;
  for (const UhfInquiry& q : run.uhf_inquiries) {
    std::set<TagId> ids;
    for (const UhfAntennaReads& a : q.antennas) {
      for (const UhfTagCount& c : a.tags) {
        if (c.count > 0) ids.insert(c.tag);
      }
    }
    sum += double(ids.size());
    most = std::max(most, double(ids.size()));
  }
  return {run.uhf_inquiries.empty() ? 0.0 : sum / double(run.uhf_inquiries.size()), most};
}

/// Median and 90th percentile of the true antenna-tag distance over all detections.
std::pair<double, double> read_distances(const Run& run, const std::vector<Pose2>& truth) {
  std::map<TagId, Vec2> tags;
  for (const TagTruth& t : run.tag_truth) tags[t.tag] = t.position;
  const std::vector<Pose2>& mounts = run.info.robot_description.T_robot_uhf_antennas;
  std::vector<double> d;
  for (std::size_t k = 0; k < run.uhf_inquiries.size(); ++k) {
    for (const UhfAntennaReads& a : run.uhf_inquiries[k].antennas) {
      if (a.antenna >= mounts.size()) continue;
      const Vec2 antenna = (truth[k] * mounts[a.antenna]).translation();
      for (const UhfTagCount& c : a.tags) {
        const auto it = tags.find(c.tag);
        if (c.count > 0 && it != tags.end()) d.push_back((it->second - antenna).norm());
      }
    }
  }
  if (d.empty()) return {0.0, 0.0};
  std::sort(d.begin(), d.end());
  return {d[d.size() / 2], d[std::min(d.size() - 1, d.size() * 9 / 10)]};
}

/// What the classifier could and did find, against truth, per combined fingerprint i
/// (inquiry index): true revisits are fingerprints with an earlier one the travel rule allows
/// inside the LC+ label region (|delta d| < label distance, |delta theta| <= label turn).
struct RevisitTruth {
  const std::vector<Pose2>& truth;
  const fingerprints::FingerprintConfig& config;
  double distance(std::size_t i, std::size_t j) const {
    return (truth[i].translation() - truth[j].translation()).norm();
  }
  bool in_label(std::size_t i, std::size_t j) const {
    return distance(i, j) < config.label_max_distance_m &&
           std::abs(wrap_angle(truth[i].yaw() - truth[j].yaw())) <= config.label_max_rotation_rad;
  }
};

/// Per inquiry i: the true distance to the nearest earlier pose the travel rule allows with the
/// heading within the label turn, if below `radius` (else nothing): the lateral offset of a
/// revisit, since inquiries lie ~0.1 m apart along the path.
std::vector<double> revisit_offsets(const std::vector<fingerprints::Fingerprint>& combined,
                                    const RevisitTruth& t,
                                    double radius) {
  std::vector<double> out;
  for (std::size_t i = 0; i < combined.size(); ++i) {
    const std::size_t horizon = fingerprints::loop_horizon(combined, i, t.config.min_loop_travel_m);
    double best = radius;
    for (std::size_t j = 0; j < horizon; ++j) {
      if (std::abs(wrap_angle(t.truth[i].yaw() - t.truth[j].yaw())) <=
          t.config.label_max_rotation_rad) {
        best = std::min(best, t.distance(i, j));
      }
    }
    if (best < radius) out.push_back(best);
  }
  return out;
}

std::vector<std::uint8_t> true_revisits(const std::vector<fingerprints::Fingerprint>& combined,
                                        const RevisitTruth& t) {
  std::vector<std::uint8_t> out(combined.size(), 0);
  for (std::size_t i = 0; i < combined.size(); ++i) {
    const std::size_t horizon =
        fingerprints::loop_horizon(combined, i, t.config.min_loop_travel_m);
    for (std::size_t j = 0; j < horizon && !out[i]; ++j) out[i] = t.in_label(i, j);
  }
  return out;
}

void put_stats(std::map<std::string, double>& v, const std::string& prefix,
               const eval::ErrorStats& s) {
  v[prefix + "mean_m"] = s.mean;
  v[prefix + "std_m"] = s.std;
  v[prefix + "median_m"] = s.median;
  v[prefix + "max_m"] = s.max;
}

std::string fmt(const char* format, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, format, a, b, c, d);
  return buf;
}

/// Statistics over the tours of one value.
eval::ErrorStats over_tours(const std::vector<std::map<std::string, double>>& tours,
                            const std::string& key) {
  std::vector<double> values;
  for (const auto& t : tours) {
    const auto it = t.find(key);
    if (it != t.end()) values.push_back(it->second);
  }
  return eval::error_stats(values);
}

/// Mean over the tours of one value; 0 without tours.
double mean_over_tours(const std::vector<std::map<std::string, double>>& tours,
                       const std::string& key) {
  return tours.empty() ? 0.0 : over_tours(tours, key).mean;
}

/// Smallest and largest value of `key` over the tours; 0 without tours.
double min_over_tours(const std::vector<std::map<std::string, double>>& tours,
                      const std::string& key) {
  std::vector<double> values;
  for (const auto& t : tours) {
    if (const auto it = t.find(key); it != t.end()) values.push_back(it->second);
  }
  return values.empty() ? 0.0 : *std::min_element(values.begin(), values.end());
}
double max_over_tours(const std::vector<std::map<std::string, double>>& tours,
                      const std::string& key) {
  return tours.empty() ? 0.0 : over_tours(tours, key).max;
}

/// The tours whose value of `key` is positive.
std::vector<std::map<std::string, double>> tours_with(
    const std::vector<std::map<std::string, double>>& tours, const std::string& key) {
  std::vector<std::map<std::string, double>> out;
  for (const auto& t : tours) {
    const auto it = t.find(key);
    if (it != t.end() && it->second > 0) out.push_back(t);
  }
  return out;
}

/// The tours with at least one constraint at threshold p.
std::vector<std::map<std::string, double>> with_loops(
    const std::vector<std::map<std::string, double>>& tours, double p) {
  return tours_with(tours, threshold_key(p, "loops"));
}

/// Lateral offset at revisits over tours: rms over all their near revisits (pooled) and the
/// median of the tours' medians.
std::string revisit_offsets_cell(const std::vector<std::map<std::string, double>>& tours) {
  double ss = 0.0;
  double n = 0.0;
  for (const auto& t : tours) {
    const double k = t.at("near_revisits");
    ss += k * t.at("revisit_offset_rms_m") * t.at("revisit_offset_rms_m");
    n += k;
  }
  const eval::ErrorStats medians =
      over_tours(tours_with(tours, "near_revisits"), "revisit_offset_median_m");
  return fmt(" %.3f / %.3f |", n > 0 ? std::sqrt(ss / n) : 0.0, medians.median);
}

/// Mean constraint error over tours with constraints, and its parts along and across the path.
std::string constraint_error_cells(const std::vector<std::map<std::string, double>>& with_loops,
                                   double threshold) {
  return fmt(" %.3f | %.3f / %.3f |",
             mean_over_tours(with_loops, threshold_key(threshold, "loop_error_m")),
             mean_over_tours(with_loops, threshold_key(threshold, "loop_error_along_m")),
             mean_over_tours(with_loops, threshold_key(threshold, "loop_error_lateral_m")));
}

struct PaperRow {
  double threshold, mean, std, median, max;
};
constexpr PaperRow kTable1[] = {{0.5, 0.403, 0.194, 0.350, 0.917}, {0.6, 0.419, 0.190, 0.364, 0.838},
                                {0.7, 0.408, 0.173, 0.350, 0.840}, {0.8, 0.397, 0.105, 0.412, 0.568},
                                {0.9, 0.417, 0.166, 0.436, 0.661}, {1.0, 0.436, 0.197, 0.401, 0.858}};
struct PaperPower {
  double reduction_db, mean, std, median, max, tags;
};
constexpr PaperPower kTable3[] = {{0, 0.446, 0.091, 0.415, 0.568, 11.5},
                                  {4, 0.296, 0.093, 0.301, 0.424, 9.4},
                                  {8, 0.260, 0.157, 0.226, 0.491, 4.8},
                                  {12, 0.259, 0.115, 0.256, 0.467, 3.2}};

}  // namespace

std::string threshold_key(double threshold, const std::string& name) {
  return fmt("p%.2f_", threshold) + name;
}

Run simulate_vorst_tour(const VorstTourSpec& spec) {
  const WorldAndTours wt = world_and_tours(spec);
  if (spec.tour >= wt.tours.size()) {
    throw std::invalid_argument("vorst tour " + std::to_string(spec.tour) + " does not exist (0.." +
                                std::to_string(wt.tours.size() - 1) + ")");
  }
  const sim::Tour& tour = wt.tours[spec.tour];
  sim::RobotConfig robot = sim::robot_preset("vorst");
  robot.uhf.power_dbm = kFullPowerDbm - spec.power_reduction_db;
  sim::SimulationConfig sc;
  sc.seed = spec.seed;
  sc.fading_seed = spec.world_seed;
  return sim::simulate_robot(*wt.world, robot, tour.start, tour.waypoints, sc);
}

std::map<std::string, double> run_vorst_tour(const VorstTourSpec& spec) {
  const auto start = std::chrono::steady_clock::now();
  const Run run = simulate_vorst_tour(spec);
  const fingerprints::PreparedRun prepared = fingerprints::prepare_run(run, spec.pipeline);
  std::map<std::string, double> v;
  const auto [tags_mean, tags_max] = tags_per_inquiry(run);
  v["inquiries"] = double(run.uhf_inquiries.size());
  v["tags_per_inquiry"] = tags_mean;
  v["max_tags_per_inquiry"] = tags_max;
  v["training_vectors"] = double(prepared.model.training.size());
  v["length_m"] = prepared.combined.empty() ? 0.0 : prepared.combined.back().odometry.travel_m;
  const std::vector<fingerprints::Fingerprint> raw = fingerprints::make_fingerprints(
      run, prepared.antennas, fingerprints::odometry_at_inquiries(run));
  // Diagnostics against truth (Table III): how near the reads are, and the classifier's
  // precision, recall and resolution at each threshold.
  const std::vector<Pose2> truth = truth_at_inquiries(run);
  const auto [read_median, read_p90] = read_distances(run, truth);
  v["read_distance_median_m"] = read_median;
  v["read_distance_p90_m"] = read_p90;
  const RevisitTruth revisit{truth, spec.pipeline};
  const std::vector<std::uint8_t> revisits = true_revisits(prepared.combined, revisit);
  double revisit_count = 0.0;
  for (const std::uint8_t r : revisits) revisit_count += r;
  v["true_revisits"] = revisit_count;
  double p1_distance = 0.0;
  double p1_count = 0.0;
  for (const fingerprints::LoopCandidate& c : prepared.lc_positive) {
    if (c.posterior < 1.0) continue;
    p1_distance += revisit.distance(c.i, c.j);
    ++p1_count;
  }
  v["p1_true_distance_m"] = p1_count > 0 ? p1_distance / p1_count : 0.0;
  std::vector<double> offsets = revisit_offsets(prepared.combined, revisit, spec.false_loop_m);
  double offset_ss = 0.0;
  for (const double d : offsets) offset_ss += d * d;
  v["near_revisits"] = double(offsets.size());
  v["revisit_offset_rms_m"] = offsets.empty() ? 0.0 : std::sqrt(offset_ss / double(offsets.size()));
  std::sort(offsets.begin(), offsets.end());
  v["revisit_offset_median_m"] = offsets.empty() ? 0.0 : offsets[offsets.size() / 2];
  for (const double p : spec.thresholds) {
    fingerprints::FingerprintConfig config = spec.pipeline;
    config.posterior_threshold = p;
    const fingerprints::FingerprintSlamResult r = fingerprints::estimate(prepared, config);
    const std::vector<fingerprints::TagEstimate> tags = fingerprints::map_tags(
        raw, r.estimate, run.info.robot_description.T_robot_uhf_antennas, config);
    const FingerprintMetrics m = evaluate_against_truth(r, run, tags, spec.false_loop_m);
    v[threshold_key(p, "tag_error_mean_m")] = m.tags_m.mean;
    v[threshold_key(p, "tag_error_median_m")] = m.tags_m.median;
    if (!v.count("odometry_mean_m")) put_stats(v, "odometry_", m.odometry_m);
    put_stats(v, threshold_key(p, ""), m.estimate_m);
    v[threshold_key(p, "loops")] = double(m.loops.size());
    v[threshold_key(p, "false_loops")] = double(m.false_loops);
    v[threshold_key(p, "loop_error_m")] = m.loop_translation_mean_m;
    v[threshold_key(p, "loop_error_deg")] = m.loop_rotation_mean_deg;
    // The constraints' true displacement in the earlier pose's frame: along its heading (how
    // well the fingerprints place a revisit along the path) and across it (the revisit's
    // lateral offset, which a constraint claiming 0 cannot tell from a place error).
    double along = 0.0;
    double lateral = 0.0;
    for (const LoopClosureError& e : m.loops) {
      const Vec2 d = (truth[e.candidate.j].inverse() * truth[e.candidate.i]).translation();
      along += std::abs(d.x());
      lateral += std::abs(d.y());
    }
    const double n_loops = double(m.loops.size());
    v[threshold_key(p, "loop_error_along_m")] = n_loops > 0 ? along / n_loops : 0.0;
    v[threshold_key(p, "loop_error_lateral_m")] = n_loops > 0 ? lateral / n_loops : 0.0;
    // Candidates (p >= theta_p, before screening) inside the label region in truth, and the
    // share of true revisits with a candidate less than 1 m away in truth.
    double in_label = 0.0;
    std::vector<std::uint8_t> found(revisits.size(), 0);
    for (const fingerprints::LoopCandidate& c : r.candidates) {
      in_label += revisit.in_label(c.i, c.j);
      if (revisit.distance(c.i, c.j) < spec.false_loop_m) found[c.i] = 1;
    }
    double recalled = 0.0;
    for (std::size_t i = 0; i < revisits.size(); ++i) recalled += revisits[i] && found[i];
    v[threshold_key(p, "candidates")] = double(r.candidates.size());
    v[threshold_key(p, "candidate_precision")] =
        r.candidates.empty() ? 0.0 : in_label / double(r.candidates.size());
    v[threshold_key(p, "revisit_recall")] = revisit_count > 0 ? recalled / revisit_count : 0.0;
    // With a robust kernel: the kernel's weight rho'(chi2) of each kept loop edge at the
    // optimum, true and false ones apart (1 without a kernel: every edge counts fully).
    const std::size_t first_loop = r.graph.pose_edges().size() - r.loop_closures.size();
    double weight_true = 0.0;
    double weight_false = 0.0;
    double effective_false = 0.0;
    double weight_true_min = 1.0;
    double weight_false_max = 0.0;
    for (std::size_t l = 0; l < m.loops.size(); ++l) {
      const double chi2 = graph::edge_chi2(r.graph, r.graph.pose_edges()[first_loop + l]);
      const double w = graph::evaluate_kernel(config.optimizer.robust, chi2).weight;
      if (m.loops[l].is_false) {
        weight_false += w;
        effective_false += w >= 0.5;
        weight_false_max = std::max(weight_false_max, w);
      } else {
        weight_true += w;
        weight_true_min = std::min(weight_true_min, w);
      }
    }
    v[threshold_key(p, "loop_weight_true_min")] = weight_true_min;
    v[threshold_key(p, "loop_weight_false_max")] = weight_false_max;
    const double n_false = double(m.false_loops);
    const double n_true = double(m.loops.size()) - n_false;
    v[threshold_key(p, "loop_weight_true")] = n_true > 0 ? weight_true / n_true : 0.0;
    v[threshold_key(p, "loop_weight_false")] = n_false > 0 ? weight_false / n_false : 0.0;
    v[threshold_key(p, "effective_false_loops")] = effective_false;
    // The loops the consistency check dropped (config.loop_max_chi2), and how many were false.
    fingerprints::FingerprintSlamResult dropped = r;
    dropped.loop_closures = r.rejected_loop_closures;
    v[threshold_key(p, "rejected_loops")] = double(r.rejected_loop_closures.size());
    v[threshold_key(p, "rejected_false_loops")] =
        double(evaluate_against_truth(dropped, run, {}, spec.false_loop_m).false_loops);
    // The loops the kernel-weight pruning removed (config.loop_min_kernel_weight).
    dropped.loop_closures = r.pruned_loop_closures;
    v[threshold_key(p, "pruned_loops")] = double(r.pruned_loop_closures.size());
    v[threshold_key(p, "pruned_false_loops")] =
        double(evaluate_against_truth(dropped, run, {}, spec.false_loop_m).false_loops);
  }
  v["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return v;
}

std::string vorst_table1(const std::vector<std::map<std::string, double>>& tours,
                         const std::vector<double>& thresholds) {
  std::ostringstream out;
  out << "| theta_p | ours: mean +- std [m] | median | max | paper: mean +- std | median | max |\n"
      << "|---|---|---|---|---|---|---|\n";
  for (const double p : thresholds) {
    const eval::ErrorStats s = over_tours(tours, threshold_key(p, "mean_m"));
    out << fmt("| %.1f | %.3f +- %.3f | %.3f |", p, s.mean, s.std, s.median) << fmt(" %.3f |", s.max);
    bool found = false;
    for (const PaperRow& row : kTable1) {
      if (std::abs(row.threshold - p) < 1e-9) {
        out << fmt(" %.3f +- %.3f | %.3f | %.3f |", row.mean, row.std, row.median, row.max);
        found = true;
      }
    }
    if (!found) out << " - | - | - |";
    out << "\n";
  }
  const eval::ErrorStats o = over_tours(tours, "odometry_mean_m");
  out << fmt("| odometry | %.3f +- %.3f | %.3f | %.3f |", o.mean, o.std, o.median, o.max)
      << " 1.27 +- 0.65 | - | 2.40 |\n";
  out << fmt("\n%.0f tours; statistics over the tours' mean residual errors per node.\n",
             double(tours.size()));
  return out.str();
}

std::string vorst_table2(const std::vector<std::map<std::string, double>>& tours,
                         const std::vector<double>& thresholds) {
  std::ostringstream out;
  out << "| theta_p | constraint error [m] | [deg] | constraints per tour | false per tour | "
         "dropped as inconsistent (false) per tour | pruned by kernel weight (false) per tour "
         "| kernel weight true / false | lowest true / highest false | "
         "false with weight >= 0.5 per tour | paper: error |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const double p : thresholds) {
    // The error is averaged over the tours that have constraints at this threshold.
    const std::vector<std::map<std::string, double>> looped = with_loops(tours, p);
    const double err_m = mean_over_tours(looped, threshold_key(p, "loop_error_m"));
    const double err_deg = mean_over_tours(looped, threshold_key(p, "loop_error_deg"));
    out << fmt("| %.1f | %.3f | %.1f |", p, err_m, err_deg)
        << fmt(" %.1f | %.2f |", mean_over_tours(tours, threshold_key(p, "loops")),
               mean_over_tours(tours, threshold_key(p, "false_loops")))
        << fmt(" %.2f (%.2f) |", mean_over_tours(tours, threshold_key(p, "rejected_loops")),
               mean_over_tours(tours, threshold_key(p, "rejected_false_loops")))
        << fmt(" %.2f (%.2f) |", mean_over_tours(tours, threshold_key(p, "pruned_loops")),
               mean_over_tours(tours, threshold_key(p, "pruned_false_loops")))
        << fmt(" %.2f / %.2f |", mean_over_tours(looped, threshold_key(p, "loop_weight_true")),
               mean_over_tours(tours_with(tours, threshold_key(p, "false_loops")),
                               threshold_key(p, "loop_weight_false")))
        << fmt(" %.3f / %.3f |", min_over_tours(looped, threshold_key(p, "loop_weight_true_min")),
               max_over_tours(tours, threshold_key(p, "loop_weight_false_max")))
        << fmt(" %.2f |", mean_over_tours(tours, threshold_key(p, "effective_false_loops")))
        << (p >= 0.8 - 1e-9 ? " < 0.6 m, < 12 deg |\n" : " - |\n");
  }
  out << "\nKernel weight: rho'(chi2) of the kept loop edges at the optimum (1 without a robust "
         "kernel), mean over the tours that have such edges; lowest true / highest false: over "
         "all kept edges of all tours (0 when there is none). Paper (text of Sect. V; the table's "
         "cells are not in our copy): constraint errors below 0.6 m and 12 deg for theta_p >= 0.8, "
         "falling as theta_p grows.\n";
  return out.str();
}

std::string vorst_table3(const std::map<double, std::vector<std::map<std::string, double>>>& by_power,
                         double threshold) {
  std::ostringstream out;
  out << "| power | ours: mean +- std [m] | median | max | tags/inquiry | reads: median / p90 "
         "[m] | constraints per tour | constraint error [m] | candidate precision | revisit "
         "recall | p = 1 pairs apart [m] | paper: mean +- std | median | max | tags |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [reduction, tours] : by_power) {
    const eval::ErrorStats s = over_tours(tours, threshold_key(threshold, "mean_m"));
    out << (reduction == 0.0 ? std::string("| full |") : fmt("| -%.0f dB |", reduction))
        << fmt(" %.3f +- %.3f | %.3f | %.3f |", s.mean, s.std, s.median, s.max)
        << fmt(" %.1f |", mean_over_tours(tours, "tags_per_inquiry"))
        << fmt(" %.2f / %.2f |", mean_over_tours(tours, "read_distance_median_m"),
               mean_over_tours(tours, "read_distance_p90_m"))
        << fmt(" %.1f | %.3f |", mean_over_tours(tours, threshold_key(threshold, "loops")),
               mean_over_tours(with_loops(tours, threshold), threshold_key(threshold, "loop_error_m")))
        << fmt(" %.3f | %.3f |",
               mean_over_tours(tours, threshold_key(threshold, "candidate_precision")),
               mean_over_tours(tours, threshold_key(threshold, "revisit_recall")))
        << fmt(" %.3f |", mean_over_tours(tours, "p1_true_distance_m"));
    bool found = false;
    for (const PaperPower& row : kTable3) {
      if (std::abs(row.reduction_db - reduction) < 1e-9) {
        out << fmt(" %.3f +- %.3f | %.3f | %.3f |", row.mean, row.std, row.median, row.max)
            << fmt(" %.1f |", row.tags);
        found = true;
      }
    }
    if (!found) out << " - | - | - | - |";
    out << "\n";
  }
  out << fmt("\ntheta_p = %.1f.", threshold)
      << " Reads: true antenna-tag distance of the detections. Candidate precision: share of the "
         "candidates (p >= theta_p, before screening) whose poses lie in the LC+ label region in "
         "truth (< 0.5 m, <= 30 deg). Revisit recall: share of the true revisits (fingerprints "
         "with an earlier one >= 20 m of travel back in the label region) with a candidate < 1 m "
         "away in truth. p = 1 pairs apart: mean true distance of the pairs the classifier gives "
         "16 of 16 votes. Means over the tours.\n";
  return out.str();
}

std::string vorst_wander_table(const std::map<double, VorstWanderRuns>& by_wander,
                               double threshold) {
  const auto key = [threshold](const std::string& name) { return threshold_key(threshold, name); };
  std::ostringstream out;
  out << "| wander sigma [m] | power | mean +- std [m] | median | max | false per tour | "
         "constraints per tour | constraint error [m] | along / across [m] | candidate precision | "
         "revisit recall | p = 1 pairs apart [m] | tags/inquiry | odometry [m] | revisit offset "
         "rms / median [m] |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [sigma, runs] : by_wander) {
    for (const auto& [reduction, tours] : runs.by_power) {
      const eval::ErrorStats s = over_tours(tours, key("mean_m"));
      out << fmt("| %.2f |", sigma)
          << (reduction == 0.0 ? std::string(" full |") : fmt(" -%.0f dB |", reduction))
          << fmt(" %.3f +- %.3f | %.3f | %.3f |", s.mean, s.std, s.median, s.max)
          << fmt(" %.2f | %.1f |", mean_over_tours(tours, key("false_loops")),
                 mean_over_tours(tours, key("loops")))
          << constraint_error_cells(with_loops(tours, threshold), threshold)
          << fmt(" %.3f |",
                 mean_over_tours(tours_with(tours, key("candidates")), key("candidate_precision")))
          << fmt(" %.3f |",
                 mean_over_tours(tours_with(tours, "true_revisits"), key("revisit_recall")))
          << fmt(" %.3f |",
                 mean_over_tours(tours_with(tours, "p1_true_distance_m"), "p1_true_distance_m"))
          << fmt(" %.1f | %.3f |", mean_over_tours(tours, "tags_per_inquiry"),
                 mean_over_tours(tours, "odometry_mean_m"))
          << revisit_offsets_cell(tours) << "\n";
    }
  }
  out << "\n| wander sigma [m] | Table I: mean +- std [m] | median | max | false kept (all tours) "
         "| constraints per tour | constraint error [m] | along / across [m] | odometry mean +- "
         "std [m] | revisit offset rms / median [m] | tours |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [sigma, runs] : by_wander) {
    const auto& tours = runs.full_power;
    const eval::ErrorStats s = over_tours(tours, key("mean_m"));
    const eval::ErrorStats o = over_tours(tours, "odometry_mean_m");
    double false_kept = 0.0;
    for (const auto& t : tours) false_kept += t.at(key("false_loops"));
    out << fmt("| %.2f |", sigma)
        << fmt(" %.3f +- %.3f | %.3f | %.3f |", s.mean, s.std, s.median, s.max)
        << fmt(" %.0f | %.1f |", false_kept, mean_over_tours(tours, key("loops")))
        << constraint_error_cells(with_loops(tours, threshold), threshold)
        << fmt(" %.3f +- %.3f |", o.mean, o.std) << revisit_offsets_cell(tours)
        << fmt(" %.0f |\n", double(tours.size()));
  }
  out << fmt("\ntheta_p = %.1f, no robust kernel.", threshold)
      << " Upper table: tours 0-6 per power (Table III); lower: the 13 tours at full power "
         "(Table I). Precision, recall and p = 1 distance are means over the tours that have "
         "candidates, true revisits and p = 1 pairs; revisit offset: true distance from each "
         "inquiry to the nearest earlier pose (>= 20 m of travel back, heading within 30 deg) "
         "when < 1 m: rms over all tours' revisits, median of the tours' medians. Along / across: "
         "the constraints' true displacement in the earlier pose's frame (mean |x|, |y|).\n";
  return out.str();
}

}  // namespace rfidslam::experiments
