#include "rfidslam/core/gaussian.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

namespace rfidslam {

template <int N>
Gaussian<N> fuse(const Gaussian<N>& a, const Gaussian<N>& b) {
  using Matrix = Eigen::Matrix<double, N, N>;
  const Matrix S = a.cov + b.cov;
  const Eigen::LLT<Matrix> llt(S);
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument("fuse: the sum of the covariances is not positive definite");
  }
  const Matrix K = llt.solve(a.cov.transpose()).transpose();  // Sa (Sa + Sb)^-1
  Gaussian<N> out;
  out.mean = a.mean + K * (b.mean - a.mean);
  out.cov = a.cov - K * a.cov;
  symmetrize(out.cov);
  return out;
}

PoseWithCovariance fuse(const PoseWithCovariance& a, const PoseWithCovariance& b) {
  Gaussian3 ga{a.pose.vector(), a.cov};
  Vec3 mb = b.pose.vector();
  mb.z() = a.pose.yaw() + wrap_angle(b.pose.yaw() - a.pose.yaw());
  const Gaussian3 fused = fuse(ga, Gaussian3{mb, b.cov});
  return {Pose2::from_vector(fused.mean), fused.cov};
}

template <int N>
double mahalanobis_squared(const Gaussian<N>& g, const Eigen::Matrix<double, N, 1>& x) {
  const Eigen::Matrix<double, N, 1> d = x - g.mean;
  return d.dot(g.cov.ldlt().solve(d));
}

template <int N>
Eigen::Matrix<double, N, 1> sample(const Gaussian<N>& g, std::mt19937_64& rng) {
  // Eigen-decomposition rather than Cholesky, so that semi-definite covariances work too.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eig(g.cov);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Matrix<double, N, 1> z;
  for (int i = 0; i < N; ++i) {
    z(i) = normal(rng) * std::sqrt(std::max(0.0, eig.eigenvalues()(i)));
  }
  return g.mean + eig.eigenvectors() * z;
}

Ellipse covariance_ellipse(const Cov2& cov) {
  const Eigen::SelfAdjointEigenSolver<Cov2> eig(cov);
  const Vec2 major = eig.eigenvectors().col(1);
  return {std::sqrt(std::max(0.0, eig.eigenvalues()(1))),
          std::sqrt(std::max(0.0, eig.eigenvalues()(0))), std::atan2(major.y(), major.x())};
}

template Gaussian<2> fuse(const Gaussian<2>&, const Gaussian<2>&);
template Gaussian<3> fuse(const Gaussian<3>&, const Gaussian<3>&);
template double mahalanobis_squared(const Gaussian<2>&, const Eigen::Matrix<double, 2, 1>&);
template double mahalanobis_squared(const Gaussian<3>&, const Eigen::Matrix<double, 3, 1>&);
template Eigen::Matrix<double, 2, 1> sample(const Gaussian<2>&, std::mt19937_64&);
template Eigen::Matrix<double, 3, 1> sample(const Gaussian<3>&, std::mt19937_64&);

}  // namespace rfidslam
