#include "rfidslam/eval/nees.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

namespace rfidslam::eval {
namespace {

template <int N>
double nees_of(const Eigen::Matrix<double, N, 1>& e, const Eigen::Matrix<double, N, N>& P) {
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(P);
  if (llt.info() != Eigen::Success || !P.allFinite()) {
    throw std::invalid_argument("nees: covariance is not positive definite");
  }
  return e.dot(llt.solve(e));
}

// Regularised lower incomplete gamma P(a, x) (Numerical Recipes, 3rd ed., Sec. 6.2): series
// for x < a + 1, Lentz's continued fraction for Q = 1 - P otherwise.
double gamma_p_series(double a, double x) {
  double term = 1.0 / a;
  double sum = term;
  for (int n = 1; n < 1000; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * 1e-16) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

double gamma_q_continued_fraction(double a, double x) {
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a;
  double c = 1.0 / kTiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double step = d * c;
    h *= step;
    if (std::abs(step - 1.0) < 1e-16) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

}  // namespace

double nees(const PoseWithCovariance& estimate, const Pose2& truth) {
  Vec3 e = estimate.pose.vector() - truth.vector();
  e.z() = wrap_angle(estimate.pose.yaw() - truth.yaw());
  return nees_of<3>(e, estimate.cov);
}

double nees(const Gaussian2& estimate, const Vec2& truth) {
  return nees_of<2>((estimate.mean - truth).eval(), estimate.cov);
}

double chi_square_cdf(double x, double dof) {
  if (!(dof > 0.0)) throw std::invalid_argument("chi_square_cdf: dof must be positive");
  if (!(x > 0.0)) return 0.0;
  const double a = 0.5 * dof;
  const double half_x = 0.5 * x;
  if (half_x < a + 1.0) return gamma_p_series(a, half_x);
  return 1.0 - gamma_q_continued_fraction(a, half_x);
}

double chi_square_quantile(double p, double dof) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("chi_square_quantile: p not in (0, 1)");
  if (!(dof > 0.0)) throw std::invalid_argument("chi_square_quantile: dof must be positive");
  double lo = 0.0;
  double hi = dof + 10.0 * std::sqrt(2.0 * dof) + 10.0;
  while (chi_square_cdf(hi, dof) < p) hi *= 2.0;
  // Bisection: the cdf is monotone, and 200 halvings reach double precision.
  for (int i = 0; i < 200 && hi - lo > 1e-13 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chi_square_cdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

NeesBounds mean_nees_bounds(int dof, std::size_t samples, double confidence) {
  if (dof <= 0 || samples == 0 || !(confidence > 0.0 && confidence < 1.0)) {
    throw std::invalid_argument("mean_nees_bounds: needs dof > 0, samples > 0, 0 < confidence < 1");
  }
  const double n = static_cast<double>(samples);
  const double total_dof = n * dof;
  const double tail = 0.5 * (1.0 - confidence);
  return {chi_square_quantile(tail, total_dof) / n, chi_square_quantile(1.0 - tail, total_dof) / n};
}

NeesSummary summarize_nees(std::span<const double> nees_values, int dof, double confidence) {
  if (nees_values.empty()) throw std::invalid_argument("summarize_nees: no values");
  NeesSummary summary;
  summary.count = nees_values.size();
  double sum = 0.0;
  for (const double v : nees_values) sum += v;
  summary.mean = sum / static_cast<double>(summary.count);
  summary.bounds = mean_nees_bounds(dof, summary.count, confidence);
  summary.consistent = summary.bounds.lower <= summary.mean && summary.mean <= summary.bounds.upper;
  return summary;
}

}  // namespace rfidslam::eval
