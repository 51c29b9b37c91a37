// Covariance table of loop-closure constraints by posterior (Vorst & Zell 2010, Sect. IV-B.3).
#include "rfidslam/fingerprints/covariance_table.hpp"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

namespace rfidslam::fingerprints {
namespace {

std::size_t bin_of(double posterior, std::size_t k) {
  const double b = std::round(std::clamp(posterior, 0.0, 1.0) * double(k));
  return static_cast<std::size_t>(b);
}

/// Relative poses of the LC+ rows, grouped by the bin of their leave-one-out posterior.
std::vector<std::vector<Pose2>> group_positives(const TrainingSet& training,
                                                const KnnClassifier& classifier) {
  std::vector<std::size_t> bin(training.size(), 0);
  tbb::parallel_for(std::size_t{0}, training.size(), [&](std::size_t r) {
    if (training.positive[r]) bin[r] = bin_of(classifier.posterior_without(r), classifier.k());
  });
  std::vector<std::vector<Pose2>> groups(classifier.k() + 1);
  for (std::size_t r = 0; r < training.size(); ++r) {
    if (training.positive[r]) groups[bin[r]].push_back(training.relative[r]);
  }
  return groups;
}

/// The poses of bin b, widened symmetrically until there are at least `wanted` (or all bins).
std::vector<Pose2> pooled(const std::vector<std::vector<Pose2>>& groups, std::size_t b,
                          std::size_t wanted) {
  std::vector<Pose2> out = groups[b];
  for (std::size_t r = 1; out.size() < wanted && r < groups.size(); ++r) {
    if (b >= r) out.insert(out.end(), groups[b - r].begin(), groups[b - r].end());
    if (b + r < groups.size()) out.insert(out.end(), groups[b + r].begin(), groups[b + r].end());
  }
  return out;
}

}  // namespace

Gaussian3 relative_pose_statistics(const std::vector<Pose2>& relative, double min_sigma_m,
                                   double min_sigma_rad) {
  Gaussian3 g;
  g.mean.setZero();
  g.cov.setZero();
  if (!relative.empty()) {
    for (const Pose2& p : relative) g.mean += p.vector();
    g.mean /= double(relative.size());
    for (const Pose2& p : relative) {
      Vec3 d = p.vector() - g.mean;
      d.z() = wrap_angle(d.z());
      g.cov += d * d.transpose();
    }
    g.cov /= double(std::max<std::size_t>(relative.size() - 1, 1));
  }
  const Vec3 floor(min_sigma_m * min_sigma_m, min_sigma_m * min_sigma_m,
                   min_sigma_rad * min_sigma_rad);
  for (int d = 0; d < 3; ++d) g.cov(d, d) = std::max(g.cov(d, d), floor(d));
  return g;
}

CovarianceTable::CovarianceTable(const TrainingSet& training, const KnnClassifier& classifier,
                                 const FingerprintConfig& config) {
  const std::vector<std::vector<Pose2>> groups = group_positives(training, classifier);
  bins_.resize(groups.size());
  for (std::size_t b = 0; b < groups.size(); ++b) {
    const std::vector<Pose2> poses = pooled(groups, b, config.covariance_min_samples);
    Gaussian3 relative = relative_pose_statistics(poses, config.covariance_min_sigma_m,
                                                  config.covariance_min_sigma_rad);
    if (config.covariance_about_zero) {
      // The loop edge measures zero: its error is the offset from zero, mean included.
      relative.cov += relative.mean * relative.mean.transpose();
    }
    bins_[b] = CovarianceBin{.posterior = double(b) / double(classifier.k()),
                             .samples = groups[b].size(),
                             .pooled_samples = poses.size(),
                             .relative = relative};
  }
}

const CovarianceBin& CovarianceTable::lookup(double posterior) const {
  if (bins_.empty()) throw std::logic_error("CovarianceTable: empty table");
  const std::size_t k = bins_.size() - 1;
  return bins_[std::min(bin_of(posterior, k), k)];
}

}  // namespace rfidslam::fingerprints
