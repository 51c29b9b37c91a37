// Covariance table of loop-closure constraints (Vorst & Zell 2010, Sect. IV-B.3): LC+ training
// samples grouped by their k-NN posterior; per group the mean and covariance of the odometric
// relative pose (x, y, yaw) between the two fingerprints.
#pragma once

#include <cstddef>
#include <vector>

#include "rfidslam/core/gaussian.hpp"
#include "rfidslam/fingerprints/config.hpp"
#include "rfidslam/fingerprints/knn.hpp"
#include "rfidslam/fingerprints/training.hpp"

namespace rfidslam::fingerprints {

/// One posterior group: posterior = bin / k.
struct CovarianceBin {
  double posterior = 0.0;
  std::size_t samples = 0;        ///< LC+ samples with exactly this posterior
  std::size_t pooled_samples = 0; ///< samples behind mean/cov (neighbouring bins when sparse)
  Gaussian3 relative;             ///< mean and covariance of (x, y, yaw) [m, m, rad]
};

class CovarianceTable {
 public:
  CovarianceTable() = default;
  /// Groups the LC+ rows of `training` by their leave-one-out posterior under `classifier`.
  /// A bin with fewer than covariance_min_samples pools the nearest bins until it has enough
  /// (or all); each std is floored at covariance_min_sigma_*, then (covariance_about_zero) the
  /// mean's outer product is added, so cov is the second moment about the zero measurement.
  /// With no LC+ rows, every bin holds the floor covariance.
  CovarianceTable(const TrainingSet& training, const KnnClassifier& classifier,
                  const FingerprintConfig& config);

  /// The bin of posterior p (rounded to the nearest multiple of 1/k).
  const CovarianceBin& lookup(double posterior) const;
  const std::vector<CovarianceBin>& bins() const { return bins_; }

 private:
  std::vector<CovarianceBin> bins_;
};

/// Mean and covariance of relative poses (tangent log), with a floor on each std.
Gaussian3 relative_pose_statistics(const std::vector<Pose2>& relative, double min_sigma_m,
                                   double min_sigma_rad);

}  // namespace rfidslam::fingerprints
