#include "rfidslam/core/pose2.hpp"

#include <Eigen/LU>
#include <cmath>

namespace rfidslam {
namespace {

// Below this |yaw| the closed forms divide by ~0: use their Taylor series instead.
constexpr double kSmallAngle = 1e-8;

// sin(w)/w and (1 - cos(w))/w, the entries of the SE(2) "V" matrix.
void sin_by_w_and_one_minus_cos_by_w(double w, double* a, double* b) {
  if (std::abs(w) < kSmallAngle) {
    *a = 1.0 - w * w / 6.0;
    *b = w / 2.0;
  } else {
    const double half_sin = std::sin(0.5 * w);
    *a = std::sin(w) / w;
    *b = 2.0 * half_sin * half_sin / w;  // 1 - cos(w) without cancellation
  }
}

}  // namespace

Mat2 Pose2::rotation() const {
  const double c = std::cos(yaw_);
  const double s = std::sin(yaw_);
  Mat2 R;
  R << c, -s, s, c;
  return R;
}

Mat3 Pose2::adjoint() const {
  Mat3 adj = Mat3::Identity();
  adj.topLeftCorner<2, 2>() = rotation();
  adj(0, 2) = t_.y();
  adj(1, 2) = -t_.x();
  return adj;
}

Pose2 Pose2::exp(const Vec3& tau, Mat3* J_out_tau) {
  double a = 0.0;
  double b = 0.0;
  sin_by_w_and_one_minus_cos_by_w(tau.z(), &a, &b);
  const Vec2 t(a * tau.x() - b * tau.y(), b * tau.x() + a * tau.y());
  if (J_out_tau != nullptr) *J_out_tau = se2_right_jacobian(tau);
  return {t, tau.z()};
}

Vec3 Pose2::log(Mat3* J_tau_this) const {
  double a = 0.0;
  double b = 0.0;
  sin_by_w_and_one_minus_cos_by_w(yaw_, &a, &b);
  const double det = a * a + b * b;  // V = [a -b; b a], V^-1 = [a b; -b a] / det
  const Vec3 tau((a * t_.x() + b * t_.y()) / det, (-b * t_.x() + a * t_.y()) / det, yaw_);
  if (J_tau_this != nullptr) *J_tau_this = se2_right_jacobian(tau).inverse();
  return tau;
}

Pose2 Pose2::compose(const Pose2& other, Mat3* J_out_this, Mat3* J_out_other) const {
  if (J_out_this != nullptr) *J_out_this = other.inverse().adjoint();
  if (J_out_other != nullptr) *J_out_other = Mat3::Identity();
  return {t_ + rotation() * other.t_, yaw_ + other.yaw_};
}

Pose2 Pose2::inverse(Mat3* J_out_this) const {
  if (J_out_this != nullptr) *J_out_this = -adjoint();
  const Mat2 Rt = rotation().transpose();
  return {-(Rt * t_), -yaw_};
}

Pose2 Pose2::between(const Pose2& other, Mat3* J_out_this, Mat3* J_out_other) const {
  const Pose2 result = inverse().compose(other);
  if (J_out_this != nullptr) *J_out_this = -result.inverse().adjoint();
  if (J_out_other != nullptr) *J_out_other = Mat3::Identity();
  return result;
}

Vec2 Pose2::act(const Vec2& p, Eigen::Matrix<double, 2, 3>* J_out_this, Mat2* J_out_p) const {
  const Mat2 R = rotation();
  if (J_out_this != nullptr) {
    J_out_this->leftCols<2>() = R;
    J_out_this->col(2) = R * Vec2(-p.y(), p.x());
  }
  if (J_out_p != nullptr) *J_out_p = R;
  return R * p + t_;
}

Mat3 se2_right_jacobian(const Vec3& tau) {
  const double x = tau.x();
  const double y = tau.y();
  const double w = tau.z();
  Mat3 J = Mat3::Identity();
  if (std::abs(w) < 1e-6) {  // second-order series of the closed form below
    J(0, 0) = 1.0 - w * w / 6.0;
    J(0, 1) = w / 2.0;
    J(1, 0) = -w / 2.0;
    J(1, 1) = 1.0 - w * w / 6.0;
    J(0, 2) = -y / 2.0 + w * x / 6.0;
    J(1, 2) = x / 2.0 + w * y / 6.0;
    return J;
  }
  const double s = std::sin(w);
  const double half_sin = std::sin(0.5 * w);
  const double one_minus_c = 2.0 * half_sin * half_sin;  // 1 - cos(w) without cancellation
  J(0, 0) = s / w;
  J(0, 1) = one_minus_c / w;
  J(0, 2) = (x * (w - s) - y * one_minus_c) / (w * w);
  J(1, 0) = -one_minus_c / w;
  J(1, 1) = s / w;
  J(1, 2) = (x * one_minus_c + y * (w - s)) / (w * w);
  return J;
}

bool is_near(const Pose2& a, const Pose2& b, double tol) {
  return (a.translation() - b.translation()).norm() <= tol &&
         std::abs(wrap_angle(a.yaw() - b.yaw())) <= tol;
}

}  // namespace rfidslam
