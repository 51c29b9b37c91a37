// tracking-drift: per run, one simulated Kleiner search drive tracked four ways.
#include "rfidslam/experiments/tracking_experiments.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "build_once.hpp"
#include "files.hpp"
#include "rfidslam/experiments/kleiner.hpp"
#include "rfidslam/experiments/table.hpp"
#include "rfidslam/tracking/tracker.hpp"
#include "rfidslam/viz/plot.hpp"

namespace rfidslam::experiments {
namespace {
namespace fs = std::filesystem;

const std::vector<std::string> kLevels{"clean", "low", "medium", "high", "bad"};
constexpr double kWindowS = 0.2;
constexpr double kChi2Dof3_95 = 7.815;  // 95 % quantile of chi^2 with 3 dof

// The drive of a run: a generated 263 m^2 building (its own seed), a coverage tour.
KleinerScenario scenario_of(const RunSpec& spec) {
  const auto level = sim::parse_odometry_noise_level(spec.params.at("noise"));
  if (!level) throw std::invalid_argument("unknown noise level " + spec.params.at("noise"));
  return {.area_m2 = 263.0,
          .noise = *level,
          .world_seed = spec.seed,
          .run_seed = spec.seed + 1,
          .covered_share = 0.8,
          .max_tour_m = 150.0,
          .slip_zones = spec.params.at("slip") == "yes"};
}

// Errors of a tracked trajectory against truth (no alignment: tracking starts at the true
// pose), and the NEES of the filter's covariance where it is positive definite.
void add_errors(const Run& run, const tracking::TrackResult& r, bool dead_reckoning,
                const std::string& prefix, std::map<std::string, double>& values) {
  double position = 0.0;
  double heading = 0.0;
  double nees = 0.0;
  std::size_t nees_count = 0;
  std::size_t inside = 0;
  std::size_t j = 0;
  double final_error = 0.0;
  for (const tracking::TrackedPose& p : r.poses) {
    while (j + 1 < run.truth.size() && run.truth[j].t_s < p.t_s - 1e-9) ++j;
    const Pose2& truth = run.truth[j].pose;
    const Pose2& x = dead_reckoning ? p.dead_reckoning : p.estimate.pose;
    const Vec3 e(x.x() - truth.x(), x.y() - truth.y(), wrap_angle(x.yaw() - truth.yaw()));
    final_error = e.head<2>().norm();
    position += final_error;
    heading += std::abs(e.z());
    if (dead_reckoning) continue;
    const Eigen::LDLT<Mat3> ldlt(p.estimate.cov);
    if (ldlt.info() != Eigen::Success || ldlt.vectorD().minCoeff() < 1e-12) continue;
    const double n = e.dot(ldlt.solve(e));
    nees += n;
    inside += n <= kChi2Dof3_95 ? 1 : 0;
    ++nees_count;
  }
  const auto count = static_cast<double>(std::max<std::size_t>(1, r.poses.size()));
  values[prefix + "_final_m"] = final_error;
  values[prefix + "_mean_m"] = position / count;
  values[prefix + "_heading_deg"] = rad_to_deg(heading / count);
  if (!dead_reckoning && nees_count > 0) {
    values[prefix + "_nees"] = nees / static_cast<double>(nees_count);
    values[prefix + "_nees_in95"] = static_cast<double>(inside) / static_cast<double>(nees_count);
  }
}

void add_detection(const tracking::SlipModel& model, const tracking::Dataset& data,
                   const std::string& prefix, std::map<std::string, double>& values) {
  const tracking::ClassificationStats s = tracking::evaluate_slip(model, data);
  values[prefix + "_tp"] = static_cast<double>(s.true_positive);
  values[prefix + "_fp"] = static_cast<double>(s.false_positive);
  values[prefix + "_fn"] = static_cast<double>(s.false_negative);
}

template <typename Predicate>
double share(const tracking::TrackResult& r, Predicate predicate) {
  const auto n = std::count_if(r.scans.begin(), r.scans.end(), predicate);
  return static_cast<double>(n) / static_cast<double>(std::max<std::size_t>(1, r.scans.size()));
}

std::map<std::string, double> drift_run(const RunSpec& spec) {
  const KleinerScenario scenario = scenario_of(spec);
  const Run run = simulate_kleiner_run(kleiner_world(scenario), scenario);
  const KleinerSlipModels& models = kleiner_slip_models(scenario.noise);
  tracking::TrackerConfig config;
  config.start_pose = run.truth.front().pose;
  config.use_scan_matching = false;
  std::map<std::string, double> values;
  const tracking::TrackResult ekf = track(run, config);
  add_errors(run, ekf, true, "raw", values);
  add_errors(run, ekf, false, "ekf", values);
  add_errors(run, track(run, config, &models.threshold), false, "thr", values);
  add_errors(run, track(run, config, &models.tree), false, "slip", values);
  // Scan matching with the motion noise of the robot the run was simulated with (session 4),
  // and with the generic default (5 cm/sqrt(m) at every level; sessions 2-3) beside it.
  tracking::TrackerConfig calibrated = with_robot_motion_noise(config, kleiner_robot(scenario));
  add_errors(run, track(run, calibrated, &models.tree), false, "slipcal", values);
  calibrated.use_scan_matching = true;
  const tracking::TrackResult scan = track(run, calibrated, &models.tree);
  add_errors(run, scan, false, "scan", values);
  values["scan_gated_share"] = share(scan, [](const tracking::ScanLogEntry& e) { return e.gated; });
  config.use_scan_matching = true;
  add_errors(run, track(run, config, &models.tree), false, "scan0", values);
  values["scan_minus_slip_mean_m"] = values.at("scan_mean_m") - values.at("slip_mean_m");
  values["scan0_minus_slip_mean_m"] = values.at("scan0_mean_m") - values.at("slip_mean_m");
  values["scan_matched_share"] = share(
      scan, [](const tracking::ScanLogEntry& e) { return e.status == tracking::ScanStatus::kMatched; });
  const tracking::Dataset labelled = tracking::slip_dataset(run, kWindowS);
  add_detection(models.tree, labelled, "tree", values);
  add_detection(models.threshold, labelled, "threshold", values);
  double slip_s = 0.0;
  for (std::size_t i = 1; i < run.truth.size(); ++i) {
    if (run.truth[i].slipping || run.truth[i].stuck) slip_s += run.truth[i].t_s - run.truth[i - 1].t_s;
  }
  values["slip_or_stuck_share"] = slip_s / std::max(1e-9, run.truth.back().t_s);
  values["duration_s"] = run.truth.back().t_s;
  return values;
}

// A detector's confusion counts summed over a set of runs.
struct Counts {
  double tp = 0.0;
  double fp = 0.0;
  double fn = 0.0;
};
Counts counts(const std::vector<const RunResult*>& runs, const std::string& prefix) {
  Counts c;
  for (const RunResult* r : runs) {
    c.tp += r->values.at(prefix + "_tp");
    c.fp += r->values.at(prefix + "_fp");
    c.fn += r->values.at(prefix + "_fn");
  }
  return c;
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

const std::vector<std::pair<std::string, std::string>> kVariants{
    {"raw", "raw odometry"}, {"ekf", "EKF (encoders + IMU)"}, {"thr", "EKF + threshold"},
    {"slip", "EKF + slip tree"}, {"scan0", "+ scan matching, default noise"},
    {"scan", "+ scan matching, robot's noise"}};

void write_markdown(const std::vector<SummaryRow>& rows, const std::vector<RunResult>& results,
                    const fs::path& out) {
  std::ostringstream md;
  md << "| level | slip zones | n |";
  for (const auto& [key, label] : kVariants) md << ' ' << label << " final / mean [m], heading [deg] |";
  md << " scan - slip mean [m] (95 % CI) | default-noise scan - slip | scans matched | gated | "
        "EKF NEES | +slip NEES | +slip NEES, robot's noise | +scan NEES, default | "
        "+scan NEES, robot's noise (in 95 %) |\n|---|---|---|";
  for (std::size_t i = 0; i < kVariants.size() + 9; ++i) md << "---|";
  md << '\n';
  for (const SummaryRow& row : rows) {
    md << "| " << row.params.at("noise") << " | " << row.params.at("slip") << " | "
       << row.stats.at("raw_mean_m").count << " |";
    for (const auto& [key, label] : kVariants) {
      md << ' ' << fixed(row.stats.at(key + "_final_m").mean, 2) << " / "
         << fixed(row.stats.at(key + "_mean_m").mean, 2) << ", "
         << fixed(row.stats.at(key + "_heading_deg").mean, 1) << " |";
    }
    const auto value = [&](const char* key, int digits) {
      const auto it = row.stats.find(key);
      return it == row.stats.end() ? std::string("-") : fixed(it->second.mean, digits);
    };
    const CellStat& d = row.stats.at("scan_minus_slip_mean_m");
    md << ' ' << fixed(d.mean, 2) << " (" << fixed(d.mean - d.ci95, 2) << " .. " << fixed(d.mean + d.ci95, 2)
       << ") | " << value("scan0_minus_slip_mean_m", 2) << " | " << value("scan_matched_share", 2) << " | "
       << value("scan_gated_share", 3) << " |";
    for (const char* key : {"ekf_nees", "slip_nees", "slipcal_nees", "scan0_nees"}) md << ' ' << value(key, 2) << " |";
    md << ' ' << value("scan_nees", 2) << " (" << value("scan_nees_in95", 2) << ") |";
    md << '\n';
  }
  // Detection quality on these (held-out) runs, pooled per slip setting.
  md << "\n| slip zones | detector | slip/stuck samples | flagged | precision | recall |\n"
     << "|---|---|---|---|---|---|\n";
  for (const std::string slip : {"no", "yes"}) {
    std::vector<const RunResult*> runs;
    for (const RunResult& r : results) {
      if (r.spec.params.at("slip") == slip) runs.push_back(&r);
    }
    if (runs.empty()) continue;
    for (const auto& [prefix, label] :
         std::vector<std::pair<std::string, std::string>>{{"tree", "CART tree"},
                                                          {"threshold", "threshold"}}) {
      const Counts c = counts(runs, prefix);
      md << "| " << slip << " | " << label << " | " << c.tp + c.fn << " | " << c.tp + c.fp
         << " | " << (c.tp + c.fp > 0 ? fixed(c.tp / (c.tp + c.fp), 3) : "-") << " | "
         << (c.tp + c.fn > 0 ? fixed(c.tp / (c.tp + c.fn), 3) : "-") << " |\n";
    }
  }
  write_file_creating_folders(out / "tracking_drift.md", md.str());
}

// Mean position error against the noise level, one plot per slip setting.
void drift_report(const std::vector<RunResult>& results, const fs::path& out) {
  const std::vector<SummaryRow> rows = summarize_by_cell(results);
  write_summary_csv(out / "summary.csv", rows);
  write_runs_csv(out / "runs.csv", results);
  write_markdown(rows, results, out);
  for (const std::string slip : {"no", "yes"}) {
    viz::LinePlot plot{"Mean position error, slip zones: " + slip,
                       "odometry noise level (0 = clean ... 4 = bad)",
                       "mean position error [m] (mean, 95 % CI)",
                       {},
                       {},
                       {}};
    for (const auto& [key, label] : kVariants) {
      viz::Series s{label, {}, {}, {}, {}, true, true};
      for (const SummaryRow& row : rows) {
        if (row.params.at("slip") != slip) continue;
        const auto level = std::find(kLevels.begin(), kLevels.end(), row.params.at("noise"));
        s.x.push_back(static_cast<double>(level - kLevels.begin()));
        s.y.push_back(row.stats.at(key + "_mean_m").mean);
        s.y_error.push_back(row.stats.at(key + "_mean_m").ci95);
      }
      if (!s.x.empty()) plot.series.push_back(std::move(s));
    }
    if (!plot.series.empty()) viz::render_plot(plot, out / ("tracking_drift_slip_" + slip + ".png"));
  }
}

}  // namespace

const KleinerSlipModels& kleiner_slip_models(sim::OdometryNoiseLevel level) {
  return build_once(level, [&] {
    std::vector<tracking::Dataset> training;
    for (std::uint64_t i = 0; i < 8; ++i) {
      const KleinerScenario s{.area_m2 = 120.0,
                              .noise = level,
                              .world_seed = 9100 + i,
                              .run_seed = 9200 + i,
                              .covered_share = 0.8,
                              .max_tour_m = 150.0};
      training.push_back(tracking::slip_dataset(simulate_kleiner_run(kleiner_world(s), s), kWindowS));
    }
    return KleinerSlipModels{tracking::train_slip_tree(training, {.window_s = kWindowS}),
                             tracking::train_slip_threshold(training, kWindowS)};
  });
}

tracking::MotionNoise motion_noise_of(const sim::RobotConfig& robot, double keyframe_distance_m,
                                      tracking::MotionNoise base) {
  const sim::OdometryNoise& e = robot.encoders.noise;
  const double random = 0.5 * e.wheel_sigma_m;
  const double systematic = 0.5 * e.scale_sigma;
  base.sigma_d_m_per_sqrt_m =
      std::sqrt(random * random + systematic * systematic * std::max(0.0, keyframe_distance_m));
  // The encoders' turn (used without an IMU): the two sides' random errors differ by
  // wheel_sigma_m per sqrt(m) over the track; the track error (systematic, taken over 1 rad)
  // and the skid (a random walk per sqrt(rad)) grow with the turn.
  if (robot.drive.track_width_m > 0.0) base.sigma_alpha_rad_per_sqrt_m = e.wheel_sigma_m / robot.drive.track_width_m;
  base.sigma_alpha_rad_per_sqrt_rad = std::hypot(e.turn_sigma_rad, e.track_sigma);
  if (robot.imu.enabled) {
    const sim::ImuConfig& imu = robot.imu;
    base.sigma_imu_rad_per_sqrt_s =
        imu.offset_tau_s > 0.0 ? imu.offset_sigma_rad * std::sqrt(2.0 / imu.offset_tau_s) : 0.0;
    base.sigma_imu_rad_per_sqrt_s = std::hypot(base.sigma_imu_rad_per_sqrt_s, imu.bias_walk_rad_s_sqrt_s);
    base.imu_yaw_white_rad = imu.yaw_noise_rad;
  }
  return base;
}

tracking::TrackerConfig with_robot_motion_noise(tracking::TrackerConfig config,
                                                const sim::RobotConfig& robot) {
  config.motion = motion_noise_of(robot, config.scan_matcher.keyframe_distance_m, config.motion);
  return config;
}

Experiment tracking_drift_experiment() {
  return {"tracking-drift",
          "Tracking drift: raw odometry vs EKF vs + slip detector vs + scan matching, 5 noise "
          "levels, with and without slip zones, NEES (generated 263 m^2, 150 m search tours)",
          20,
          [] { return cartesian_cells({{"noise", kLevels}, {"slip", {"no", "yes"}}}); },
          drift_run,
          drift_report};
}

}  // namespace rfidslam::experiments
