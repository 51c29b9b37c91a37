// Test helpers: random poses, pose comparison, numerical Jacobians, the shared-datasets folder.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <random>
#include <string>

#include "rfidslam/core/pose2.hpp"

namespace rfidslam::testing {

inline constexpr int kTrials = 200;

/// A uniformly random pose in [-10, 10]^2 x (-pi, pi].
inline Pose2 random_pose(std::mt19937_64& rng, double extent = 10.0) {
  std::uniform_real_distribution<double> xy(-extent, extent);
  std::uniform_real_distribution<double> yaw(-kPi, kPi);
  return {xy(rng), xy(rng), yaw(rng)};
}

inline Vec3 random_tangent(std::mt19937_64& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

/// Numerical Jacobian of f: R^n -> R^m at x by central differences.
template <int M, int N>
Eigen::Matrix<double, M, N> numerical_jacobian(
    const std::function<Eigen::Matrix<double, M, 1>(const Eigen::Matrix<double, N, 1>&)>& f,
    const Eigen::Matrix<double, N, 1>& x, double h = 1e-6) {
  Eigen::Matrix<double, M, N> J;
  for (int i = 0; i < N; ++i) {
    Eigen::Matrix<double, N, 1> dx = Eigen::Matrix<double, N, 1>::Zero();
    dx(i) = h;
    J.col(i) = (f(x + dx) - f(x - dx)) / (2.0 * h);
  }
  return J;
}

/// The read-only shared folder (../shared beside the checkout), or empty if it is absent.
inline std::filesystem::path shared_dir() {
  const std::filesystem::path dir(RFIDSLAM_SHARED_DIR);
  return std::filesystem::is_directory(dir / "datasets") ? dir : std::filesystem::path{};
}

/// A file under ../shared/datasets; calls GTEST_SKIP in the caller when absent.
#define RFIDSLAM_REQUIRE_DATASET(var, relative)                                          \
  const std::filesystem::path var = ::rfidslam::testing::shared_dir().empty()            \
                                        ? std::filesystem::path{}                        \
                                        : ::rfidslam::testing::shared_dir() / "datasets" / \
                                              (relative);                                \
  if (var.empty() || !std::filesystem::exists(var))                                      \
  GTEST_SKIP() << "needs ../shared/datasets/" << (relative) << ", which is absent"

}  // namespace rfidslam::testing

#define EXPECT_POSE_NEAR(a, b, tol)                                                     \
  EXPECT_TRUE(::rfidslam::is_near((a), (b), (tol)))                                   \
      << "  " #a " = (" << (a).x() << ", " << (a).y() << ", " << (a).yaw() << ")\n  " #b \
      << " = (" << (b).x() << ", " << (b).y() << ", " << (b).yaw() << ")"

#define EXPECT_MATRIX_NEAR(a, b, tol)                                              \
  EXPECT_TRUE(((a) - (b)).cwiseAbs().maxCoeff() <= (tol))                          \
      << "  " #a " =\n" << (a) << "\n  " #b " =\n" << (b)
