// UHF detection probability, read counts and the fading field.
#include "rfidslam/sim/uhf_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "rfidslam/core/angle.hpp"
#include "rfidslam/core/errors.hpp"

namespace rfidslam::sim {

namespace {

// Distances below this are treated as this (the antenna's near field) [m].
constexpr double kMinDistanceM = 0.05;

double logistic(double x) { return 1.0 / (1.0 + std::exp(-x)); }

// Probability of one lobe with range r_m at distance d_m, given the other losses [dB].
double lobe_probability(
    const UhfModelConfig& model, double p_lobe, double r_m, double d_m, double offset_db) {
  if (p_lobe <= 0.0 || r_m <= 0.0) return 0.0;
  const double margin_db =
      10.0 * model.path_loss_exponent * std::log10(r_m / std::max(d_m, kMinDistanceM)) + offset_db;
  return p_lobe * logistic(margin_db / model.edge_db);
}

// Standard-normal quadrature: nodes on [-4.5, 4.5], weights from the density, normalised.
struct NormalQuadrature {
  static constexpr int kNodes = 37;
  std::array<double, kNodes> x{};
  std::array<double, kNodes> w{};
  NormalQuadrature() {
    double sum = 0.0;
    for (int i = 0; i < kNodes; ++i) {
      const auto k = static_cast<std::size_t>(i);
      x[k] = -4.5 + 9.0 * i / (kNodes - 1);
      w[k] = std::exp(-0.5 * x[k] * x[k]);
      sum += w[k];
    }
    for (double& wi : w) wi /= sum;
  }
};

void require(bool ok, const char* field, const std::string& why) {
  if (!ok) throw ConfigError(std::string("uhf.model.") + field + ": " + why);
}

std::uint64_t hash3(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  return mix64(a ^ mix64(b ^ mix64(c)));
}

double unit_from_bits(std::uint64_t bits) {
  // 53 random bits -> (0, 1), never 0 (log below).
  return (static_cast<double>(bits >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

double smooth_step(double t) { return t * t * (3.0 - 2.0 * t); }

}  // namespace

void UhfModelConfig::validate() const {
  require(std::isfinite(reference_power_dbm), "reference_power_dbm", "must be finite");
  require(main_range_m > 0.0, "main_range_m", "must be positive");
  require(cardioid_a >= 0.0 && cardioid_a <= 1.0, "cardioid_a", "must be in [0, 1]");
  require(p_max > 0.0 && p_max <= 1.0, "p_max", "must be in (0, 1]");
  require(tail_range_m >= 0.0, "tail_range_m", "must be >= 0");
  require(tail_p >= 0.0 && tail_p <= 1.0, "tail_p", "must be in [0, 1]");
  require(tail_cos_exponent >= 0.0, "tail_cos_exponent", "must be >= 0");
  require(back_range_m >= 0.0, "back_range_m", "must be >= 0");
  require(back_p >= 0.0 && back_p <= 1.0, "back_p", "must be in [0, 1]");
  require(max_range_m > 0.0, "max_range_m", "must be positive");
  require(path_loss_exponent >= 1.0 && path_loss_exponent <= 6.0, "path_loss_exponent",
          "must be in [1, 6]");
  require(edge_db > 0.0, "edge_db", "must be positive");
  require(fading_sigma_db >= 0.0, "fading_sigma_db", "must be >= 0");
  require(fading_correlation_m > 0.0, "fading_correlation_m", "must be positive");
  require(shadowing_sigma_db >= 0.0, "shadowing_sigma_db", "must be >= 0");
  require(shadowing_correlation_m > 0.0, "shadowing_correlation_m", "must be positive");
  require(wall_loss_db >= 0.0, "wall_loss_db", "must be >= 0");
  require(facing_loss_db >= 0.0, "facing_loss_db", "must be >= 0");
  require(mounting_loss_db >= 0.0, "mounting_loss_db", "must be >= 0");
  require(mounting_sigma_db >= 0.0, "mounting_sigma_db", "must be >= 0");
  require(reflection_p >= 0.0 && reflection_p <= 1.0, "reflection_p", "must be in [0, 1]");
  require(reflection_range_m >= 0.0, "reflection_range_m", "must be >= 0");
  require(rounds >= 1 && rounds <= 100, "rounds", "must be in [1, 100]");
}

double UhfModelConfig::read_limit_m(double power_dbm) const {
  return max_range_m *
         std::pow(10.0, (power_dbm - reference_power_dbm) / (10.0 * path_loss_exponent));
}

double UhfModelConfig::max_read_range_m(double power_dbm) const {
  // Reflections obey the same hard limit as direct reads.
  return read_limit_m(power_dbm);
}

double UhfModelConfig::total_fading_sigma_db() const {
  return std::hypot(fading_sigma_db, shadowing_sigma_db);
}

double detection_probability(const UhfModelConfig& model,
                             const UhfGeometry& geometry,
                             double power_dbm,
                             double fading_db) {
  const double theta = std::abs(wrap_angle(geometry.bearing_rad));
  const double psi = std::abs(wrap_angle(geometry.incidence_rad));
  const double cos_theta = std::cos(theta);
  const double offset_db =
      (power_dbm - model.reference_power_dbm) + fading_db - geometry.walls * model.wall_loss_db -
      model.facing_loss_db * 0.5 * (1.0 - std::cos(psi)) - geometry.tag_loss_db;
  const double d = geometry.distance_m;
  if (d > model.read_limit_m(power_dbm)) return 0.0;
  const double r_main =
      model.main_range_m * (model.cardioid_a + (1.0 - model.cardioid_a) * cos_theta);
  const double p_main = lobe_probability(model, model.p_max, r_main, d, offset_db);
  double p_tail = 0.0;
  if (cos_theta > 0.0) {
    const double p_lobe = model.tail_p * std::pow(cos_theta, model.tail_cos_exponent);
    p_tail = lobe_probability(model, p_lobe, model.tail_range_m, d, offset_db);
  }
  const double p_back =
      cos_theta < 0.0 ? lobe_probability(model, model.back_p, model.back_range_m, d, offset_db)
                      : 0.0;
  return 1.0 - (1.0 - p_main) * (1.0 - p_tail) * (1.0 - p_back);
}

double reflection_probability(const UhfModelConfig& model,
                              const UhfGeometry& geometry,
                              double power_dbm,
                              double shadowing_db) {
  if (geometry.distance_m > model.read_limit_m(power_dbm)) return 0.0;
  const double offset_db =
      (power_dbm - model.reference_power_dbm) + shadowing_db - geometry.tag_loss_db;
  return lobe_probability(model, model.reflection_p, model.reflection_range_m, geometry.distance_m,
                          offset_db);
}

double mean_detection_probability(const UhfModelConfig& model,
                                  const UhfGeometry& geometry,
                                  double power_dbm) {
  static const NormalQuadrature q;
  const double sigma = model.total_fading_sigma_db();
  if (sigma == 0.0) return detection_probability(model, geometry, power_dbm, 0.0);
  double p = 0.0;
  for (std::size_t i = 0; i < q.x.size(); ++i) {
    p += q.w[i] * detection_probability(model, geometry, power_dbm, sigma * q.x[i]);
  }
  return p;
}

double round_read_probability(double p_inquiry, int rounds) {
  if (p_inquiry <= 0.0) return 0.0;
  if (p_inquiry >= 1.0) return 1.0;
  return -std::expm1(std::log1p(-p_inquiry) / rounds);
}

std::uint32_t sample_read_count(double p_inquiry, int rounds, Rng& rng) {
  const double p_round = round_read_probability(p_inquiry, rounds);
  if (p_round <= 0.0) return 0;
  std::binomial_distribution<std::uint32_t> count(static_cast<std::uint32_t>(rounds), p_round);
  return count(rng);
}

FadingField::FadingField(std::uint64_t seed, double correlation_m)
    : seed_(seed), inverse_spacing_(1.0 / correlation_m) {
  if (!(correlation_m > 0.0)) throw std::invalid_argument("FadingField: correlation length <= 0");
}

double FadingField::lattice_gaussian(std::uint64_t key, std::int64_t i, std::int64_t j) const {
  // Box-Muller from two hashed uniforms.
  const std::uint64_t h =
      hash3(seed_ ^ key, static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(j));
  const double u1 = unit_from_bits(h);
  const double u2 = unit_from_bits(mix64(h));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

double FadingField::value(std::uint64_t key, const Vec2& p) const {
  const double gx = p.x() * inverse_spacing_;
  const double gy = p.y() * inverse_spacing_;
  const double fx = std::floor(gx);
  const double fy = std::floor(gy);
  const auto i = static_cast<std::int64_t>(fx);
  const auto j = static_cast<std::int64_t>(fy);
  const double u = smooth_step(gx - fx);
  const double v = smooth_step(gy - fy);
  const double w00 = (1.0 - u) * (1.0 - v);
  const double w10 = u * (1.0 - v);
  const double w01 = (1.0 - u) * v;
  const double w11 = u * v;
  const double sum = w00 * lattice_gaussian(key, i, j) + w10 * lattice_gaussian(key, i + 1, j) +
                     w01 * lattice_gaussian(key, i, j + 1) +
                     w11 * lattice_gaussian(key, i + 1, j + 1);
  // A weighted sum of independent unit Gaussians has variance sum(w^2): normalise to 1.
  return sum / std::sqrt(w00 * w00 + w10 * w10 + w01 * w01 + w11 * w11);
}

}  // namespace rfidslam::sim
