// Project-wide Eigen aliases: fixed-size vectors, matrices and covariances.
#pragma once

#include <Eigen/Core>

namespace rfidslam {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;
using Cov2 = Eigen::Matrix2d;  ///< 2x2 covariance [m^2]
using Cov3 = Eigen::Matrix3d;  ///< 3x3 covariance, tangent order (x, y, yaw)
using Info2 = Eigen::Matrix2d;  ///< 2x2 information = inverse covariance
using Info3 = Eigen::Matrix3d;  ///< 3x3 information, tangent order (x, y, yaw)

}  // namespace rfidslam
