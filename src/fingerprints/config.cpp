// Validation of the fingerprint pipeline's configuration, and the setting for long runs
// ("docs" below: docs/benchmarks.md, fingerprints).
#include <cmath>
#include <string>
#include <vector>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/fingerprints/config.hpp"

namespace rfidslam::fingerprints {
namespace {

void require(bool ok, const char* field, const char* rule, std::vector<std::string>& bad) {
  if (!ok) bad.push_back(std::string(field) + " " + rule);
}

bool positive(double v) { return std::isfinite(v) && v > 0.0; }
bool non_negative(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

void FingerprintConfig::validate() const {
  std::vector<std::string> bad;
  require(positive(combine_distance_m), "combine_distance_m", "must be > 0", bad);
  require(positive(combine_rotation_rad), "combine_rotation_rad", "must be > 0", bad);
  require(positive(training_max_travel_m), "training_max_travel_m", "must be > 0", bad);
  require(positive(label_max_distance_m), "label_max_distance_m", "must be > 0", bad);
  require(non_negative(label_max_rotation_rad), "label_max_rotation_rad", "must be >= 0", bad);
  require(k > 0, "k", "must be > 0", bad);
  require(covariance_min_samples > 0, "covariance_min_samples", "must be > 0", bad);
  require(positive(covariance_min_sigma_m), "covariance_min_sigma_m", "must be > 0", bad);
  require(positive(covariance_min_sigma_rad), "covariance_min_sigma_rad", "must be > 0", bad);
  require(non_negative(loop_max_chi2), "loop_max_chi2", "must be >= 0", bad);
  require(non_negative(loop_min_kernel_weight) && loop_min_kernel_weight <= 1.0,
          "loop_min_kernel_weight", "must lie in [0, 1]", bad);
  require(non_negative(support_min_offset_m) && support_min_offset_m <= support_max_offset_m,
          "support_min_offset_m", "must be in [0, support_max_offset_m]", bad);
  require(positive(support_tolerance_m), "support_tolerance_m", "must be > 0", bad);
  require(non_negative(min_loop_travel_m), "min_loop_travel_m", "must be >= 0", bad);
  require(std::isfinite(posterior_threshold) && posterior_threshold >= 0.5 &&
              posterior_threshold <= 1.0,
          "posterior_threshold", "must lie in [0.5, 1]", bad);
  require(non_negative(screening_window_m), "screening_window_m", "must be >= 0", bad);
  require(index_candidates_per_query > 0, "index_candidates_per_query", "must be > 0", bad);
  require(index_max_posting > 0, "index_max_posting", "must be > 0", bad);
  require(non_negative(index_visit_window_m), "index_visit_window_m", "must be >= 0", bad);
  require(non_negative(index_min_score), "index_min_score", "must be >= 0", bad);
  require(non_negative(index_min_weight), "index_min_weight", "must be >= 0", bad);
  require(index_stride > 0, "index_stride", "must be > 0", bad);
  require(index_coarse_stride > 0, "index_coarse_stride", "must be > 0", bad);
  require(non_negative(odometry_sigma_xy_per_sqrt_m), "odometry_sigma_xy_per_sqrt_m",
          "must be >= 0", bad);
  require(non_negative(odometry_sigma_yaw_per_sqrt_m), "odometry_sigma_yaw_per_sqrt_m",
          "must be >= 0", bad);
  require(non_negative(odometry_sigma_yaw_per_sqrt_rad), "odometry_sigma_yaw_per_sqrt_rad",
          "must be >= 0", bad);
  require(std::isfinite(online_refit_growth) && online_refit_growth > 1.0,
          "online_refit_growth", "must be > 1", bad);
  require(non_negative(tag_boresight_range_m), "tag_boresight_range_m", "must be >= 0", bad);
  require(non_negative(graph_keyframe_spacing_m), "graph_keyframe_spacing_m", "must be >= 0",
          bad);
  require(!graph_reduced || graph_keyframe_spacing_m > 0.0, "graph_reduced",
          "needs graph_keyframe_spacing_m > 0", bad);
  require(graph_polish_iterations >= 0, "graph_polish_iterations", "must be >= 0", bad);
  require(positive(odometry_min_sigma_xy_m), "odometry_min_sigma_xy_m", "must be > 0", bad);
  require(positive(odometry_min_sigma_yaw_rad), "odometry_min_sigma_yaw_rad", "must be > 0",
          bad);
  if (!optimizer.robust.odometry_exempt && optimizer.robust.type != graph::RobustKernelType::kNone) {
    bad.push_back("optimizer.robust.odometry_exempt must be true: the kernel is for loop edges");
  }
  if (bad.empty()) {
    optimizer.validate();
    return;
  }
  std::string message = "fingerprints config: ";
  for (std::size_t i = 0; i < bad.size(); ++i) message += (i ? "; " : "") + bad[i];
  throw ConfigError(message);
}

FingerprintConfig scale_config() {
  FingerprintConfig c;
  c.search = CandidateSearch::kInvertedIndex;
  c.max_training_samples = 50000;
  c.index_candidates_per_query = 4;
  c.index_max_posting = 512;  // at coarse stride 2: the same ~50 earlier visits as 1024 at 1
  c.index_visit_window_m = 2.0;
  c.index_stride = 1;  // stride 2 halves search cost but loop recall falls to 0.42 (docs)
  c.index_coarse_stride = 2;  // coarse-to-fine: loop recall 0.978 as at 1 (docs)
  // Faint entries (weight / norm < 0.1: 46 % of the entries, 6 % of the squared norm) are
  // neither posted nor looked up: a query reads ~3x fewer postings (docs, session 5).
  c.index_min_weight = 0.1;
  // Partners with s_ij < 2.5 (of at most 4) are not classified: session 5's 1.5 took -20 %
  // pairs, 2.5 another -11 %; no candidate lost at 3000, the same loops at 10^5 (docs).
  c.index_min_score = 2.5;
  // A vertex per 10 m of travel: factor flops x0.6 of 5 m's at 10^5, error 0.51 against
  // 0.52 m (docs, session 6).
  c.graph_keyframe_spacing_m = 10.0;
  c.graph_orientation_first = true;  // the synthetic odometry drifts ~100 rad per 25 km
  // From the orientation-first start dog-leg's third step changes chi2 by < 1e-4 relative: stop
  // there (3 factorisations instead of 4, the same chi2 and error at 10^4 and 10^5).
  c.optimizer.function_tolerance = 1e-4;
  // Reduced pose graph (session 7): revisits join the places of earlier keyframes, so the
  // graph solved follows the area; then 50 Gauss-Seidel sweeps on the keyframe graph and two
  // dog-leg iterations on it from there: at 3 x 10^5 the keyframe graph's error (0.862 m) in
  // 0.76x its optimisation CPU; without the two, 1.007 m (docs, session 7).
  c.graph_reduced = true;
  c.graph_polish_iterations = 2;
  // CHOLMOD's supernodal Cholesky (dense fronts through BLAS) for the reduced solve and the
  // polish: at 10^6 the keyframe graph's fill makes it x0.63 the block Cholesky's optimisation
  // CPU (7.3 against 11.7 s, the same 23 576 loops, error 1.6112947752 m against block's
  // 1.6112947752: rounding differs from the 11th digit; BM_LinearSolver, session 10); at 10^5
  // it is 0.06-0.12 s slower (0.508600911 m in both).
  c.optimizer.linear_solver = graph::LinearSolverType::kCholmodSupernodal;
  return c;
}

}  // namespace rfidslam::fingerprints
