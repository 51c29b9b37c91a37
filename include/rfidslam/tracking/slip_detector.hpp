// Slip detection from the four wheel encoders (Kleiner et al., IROS 2006, Sec. IV): a CART tree
// over the wheel-velocity differences and, when the run has an IMU, the side-speed difference
// its turn does not explain (wheel_odometry.hpp), trained on labelled drives, and a plain
// threshold on the same-side differences as the baseline. Also the model's text form
// (docs/formats.md: version 1 without, version 2 with the IMU's features).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "rfidslam/core/run_data.hpp"
#include "rfidslam/tracking/decision_tree.hpp"
#include "rfidslam/tracking/wheel_odometry.hpp"

namespace rfidslam::tracking {

/// A trained slip classifier: a tree, or the threshold baseline.
struct SlipModel {
  enum class Kind { kTree, kThreshold };
  Kind kind = Kind::kThreshold;
  double window_s = 0.2;     ///< feature window the model was trained with [s]
  DecisionTree tree;         ///< kTree: over SlipFeatures
  double threshold_m_s = 0.1;  ///< kThreshold: slip when max(|left|, |right|) > threshold

  bool is_slip(const SlipFeatures& f) const;
  /// Whether the tree splits on an IMU feature (then tracking needs the run's IMU).
  bool uses_imu() const;
  /// Whether the tree splits on a feature beyond the short window's four wheel features (its
  /// text is then version 2).
  bool needs_version_2() const;
};

/// Training settings.
struct SlipTrainingConfig {
  TreeConfig tree{.max_depth = 10, .min_samples_leaf = 20};
  double window_s = 0.2;               ///< feature window [s]
  double validation_fraction = 0.25;   ///< share of training runs used to choose the pruning alpha
  /// Candidate weights of a slip sample (slip is rare: a few % of the samples, so with weight
  /// 1 the leaves' majority vote almost never says slip); chosen with alpha on the validation
  /// runs. Empty: tree.positive_weight alone.
  std::vector<double> positive_weights = {1.0, 2.0, 4.0, 8.0, 16.0};
  void validate() const;               ///< throws ConfigError
};

/// Labelled samples of one run: one per wheel-tick step that has ground truth around it, with
/// the IMU's features if the run has an IMU; the label is "slipping or stuck" of the truth
/// state nearest to the step's end. Throws
/// std::invalid_argument if the run has no wheel ticks or no ground truth.
Dataset slip_dataset(const Run& run, double window_s);

/// Trains a tree on `runs` (datasets of slip_dataset, one per run): grows it on the first
/// runs (once per candidate positive weight, with the short window's features alone and with
/// the long window's too) and chooses the weight, the feature set and the cost-complexity
/// alpha with the best F1 on the last validation_fraction of them, then regrows on all runs
/// with those and prunes with that alpha. A single run: every feature, no pruning search.
SlipModel train_slip_tree(const std::vector<Dataset>& runs, const SlipTrainingConfig& config);

/// The threshold baseline with the best F1 on the pooled training samples.
SlipModel train_slip_threshold(const std::vector<Dataset>& runs, double window_s);

/// Confusion counts of a model on labelled samples.
ClassificationStats evaluate_slip(const SlipModel& model, const Dataset& data);

/// The model as text (format "rfidslam-slip-model 1", or 2 if needs_version_2(); docs/formats.md).
std::string slip_model_to_text(const SlipModel& model);
/// Parses slip_model_to_text output (versions 1 and 2); throws IoError("source:line: field: what").
SlipModel slip_model_from_text(std::string_view text, const std::string& source);

}  // namespace rfidslam::tracking
