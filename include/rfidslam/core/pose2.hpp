// Pose2: a rigid transform in the plane (SE(2)), with compose, inverse, between, act, exp/log
// and their Jacobians. Tangent vectors are ordered (x, y, yaw) everywhere in the project.
//
// Jacobians use right perturbations, as manif does: X (+) tau = X * exp(tau), and
// J_y_x = d(log(y(x)^-1 * y(x (+) tau))) / d(tau) at tau = 0.
#pragma once

#include "rfidslam/core/angle.hpp"
#include "rfidslam/core/types.hpp"

namespace rfidslam {

class Pose2 {
 public:
  Pose2() = default;
  Pose2(double x, double y, double yaw) : t_(x, y), yaw_(wrap_angle(yaw)) {}
  Pose2(const Vec2& translation, double yaw) : t_(translation), yaw_(wrap_angle(yaw)) {}

  static Pose2 identity() { return {}; }
  /// Pose from a vector (x, y, yaw); the yaw is wrapped.
  static Pose2 from_vector(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
  /// exp: tangent (x, y, yaw) -> pose. J_out_tau is the right Jacobian.
  static Pose2 exp(const Vec3& tau, Mat3* J_out_tau = nullptr);

  double x() const { return t_.x(); }
  double y() const { return t_.y(); }
  double yaw() const { return yaw_; }
  const Vec2& translation() const { return t_; }
  Mat2 rotation() const;
  Vec3 vector() const { return {t_.x(), t_.y(), yaw_}; }

  /// Composition this * other. J_out_this, J_out_other: Jacobians of the result.
  Pose2 compose(const Pose2& other, Mat3* J_out_this = nullptr,
                Mat3* J_out_other = nullptr) const;
  Pose2 operator*(const Pose2& other) const { return compose(other); }
  /// Inverse. J_out_this: Jacobian of the inverse.
  Pose2 inverse(Mat3* J_out_this = nullptr) const;
  /// between(other) = this^-1 * other: other expressed in this pose's frame.
  Pose2 between(const Pose2& other, Mat3* J_out_this = nullptr,
                Mat3* J_out_other = nullptr) const;
  /// Maps a point from this pose's frame into the outer frame: R p + t.
  Vec2 act(const Vec2& p, Eigen::Matrix<double, 2, 3>* J_out_this = nullptr,
           Mat2* J_out_p = nullptr) const;
  Vec2 operator*(const Vec2& p) const { return act(p); }
  /// log: pose -> tangent (x, y, yaw). J_tau_this is the inverse right Jacobian.
  Vec3 log(Mat3* J_tau_this = nullptr) const;
  /// Adjoint matrix: this * exp(tau) * this^-1 = exp(Adj * tau).
  Mat3 adjoint() const;

 private:
  Vec2 t_ = Vec2::Zero();
  double yaw_ = 0.0;
};

/// Right Jacobian of SE(2) exp at tau.
Mat3 se2_right_jacobian(const Vec3& tau);

/// True when the poses differ by at most tol in translation [m] and in yaw [rad].
bool is_near(const Pose2& a, const Pose2& b, double tol);

}  // namespace rfidslam
