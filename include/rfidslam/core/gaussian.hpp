// Gaussian estimates: fusion of two estimates (Kleiner Eq. 3-4), Mahalanobis distance,
// sampling, covariance ellipses, and pose Gaussians whose third component is an angle.
#pragma once

#include <random>

#include "rfidslam/core/pose2.hpp"
#include "rfidslam/core/types.hpp"

namespace rfidslam {

/// A Gaussian N(mean, cov) of dimension N.
template <int N>
struct Gaussian {
  Eigen::Matrix<double, N, 1> mean = Eigen::Matrix<double, N, 1>::Zero();
  Eigen::Matrix<double, N, N> cov = Eigen::Matrix<double, N, N>::Identity();
};
using Gaussian2 = Gaussian<2>;
using Gaussian3 = Gaussian<3>;

/// A pose with its covariance in tangent order (x, y, yaw), expressed in the world frame.
struct PoseWithCovariance {
  Pose2 pose;
  Cov3 cov = Cov3::Zero();
};

/// Fuses two independent estimates of one quantity (Kleiner Eq. 3-4):
/// S' = (Sa^-1 + Sb^-1)^-1, m' = S' (Sa^-1 ma + Sb^-1 mb). Computed without explicit inverses
/// as m' = ma + Sa (Sa + Sb)^-1 (mb - ma), S' = Sa - Sa (Sa + Sb)^-1 Sa, which also holds when
/// one covariance is singular. Throws std::invalid_argument if Sa + Sb is not positive definite.
template <int N>
Gaussian<N> fuse(const Gaussian<N>& a, const Gaussian<N>& b);

/// Fuses two estimates of a pose (x, y, yaw); the yaw difference is wrapped before fusing.
PoseWithCovariance fuse(const PoseWithCovariance& a, const PoseWithCovariance& b);

/// Squared Mahalanobis distance of x from N(mean, cov).
template <int N>
double mahalanobis_squared(const Gaussian<N>& g, const Eigen::Matrix<double, N, 1>& x);

/// Draws one sample of N(mean, cov) (cov must be positive semi-definite).
template <int N>
Eigen::Matrix<double, N, 1> sample(const Gaussian<N>& g, std::mt19937_64& rng);

/// The axes of a 2D covariance ellipse: half-lengths for one standard deviation and the
/// direction of the major axis.
struct Ellipse {
  double major_sigma = 0.0;  ///< [m]
  double minor_sigma = 0.0;  ///< [m]
  double angle_rad = 0.0;    ///< direction of the major axis, from +x
};
Ellipse covariance_ellipse(const Cov2& cov);

/// Symmetrises a covariance in place after an update: P = (P + P^T) / 2.
template <typename Matrix>
void symmetrize(Matrix& P) {
  P = (0.5 * (P + P.transpose())).eval();
}

}  // namespace rfidslam
