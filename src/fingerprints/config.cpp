// Validation of the fingerprint pipeline's configuration.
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

}  // namespace rfidslam::fingerprints
