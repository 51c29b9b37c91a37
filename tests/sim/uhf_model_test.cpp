// UHF detection model: shape, power scaling, read counts (chi-square), fading field statistics,
// and the fit against the measured LAAS table.
#include "rfidslam/sim/uhf_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/sim/uhf_calibration.hpp"
#include "test_support.hpp"

namespace rfidslam::sim {
namespace {

UhfGeometry at(double d, double bearing_deg) {
  UhfGeometry g;
  g.distance_m = d;
  g.bearing_rad = deg_to_rad(bearing_deg);
  return g;
}

// Distance on a bearing where the fading-free probability falls to half its peak.
double half_distance(const UhfModelConfig& m, double bearing_deg, double power_dbm) {
  double lo = 0.05;
  double hi = 20.0;
  const double half = 0.5 * detection_probability(m, at(0.05, bearing_deg), power_dbm, 0.0);
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (detection_probability(m, at(mid, bearing_deg), power_dbm, 0.0) > half ? lo : hi) = mid;
  }
  return lo;
}

TEST(UhfModel, FallsWithDistanceAndBearing) {
  const UhfModelConfig m;
  EXPECT_GT(mean_detection_probability(m, at(1.0, 0), 30), 0.9);
  EXPECT_GT(mean_detection_probability(m, at(1.0, 0), 30),
            mean_detection_probability(m, at(3.5, 0), 30));
  EXPECT_GT(mean_detection_probability(m, at(2.5, 20), 30),
            mean_detection_probability(m, at(2.5, 70), 30));
  EXPECT_EQ(mean_detection_probability(m, at(10.5, 0), 30), 0.0);
  EXPECT_GT(mean_detection_probability(m, at(8.0, 0), 30), 0.3);
  // Back lobe: close behind the antenna some reads, far behind almost none (what is left at
  // 4 m is the tail of the fading and shadowing spread, 8.9 dB).
  EXPECT_GT(mean_detection_probability(m, at(0.5, 170), 30), 0.2);
  EXPECT_LT(mean_detection_probability(m, at(4.0, 170), 30), 0.03);
}

TEST(UhfModel, PowerScalesRangeByPathLossExponent) {
  UhfModelConfig m;
  m.tail_p = 0.0;  // one lobe, so the half-probability distance is that lobe's range
  for (const double n : {2.0, 2.5, 3.0}) {
    m.path_loss_exponent = n;
    const double full = half_distance(m, 0.0, 30.0);
    const double low = half_distance(m, 0.0, 18.0);
    EXPECT_NEAR(low / full, std::pow(10.0, -12.0 / (10.0 * n)), 1e-3) << n;
  }
}

TEST(UhfModel, ReflectionsObeyTheSameLinkBudget) {
  // The reflected path's half-probability distance is R_refl 10^((dP - L_tag) / (10 n)): it
  // shrinks with transmit power and mounting loss exactly like a direct lobe; bearing, facing
  // and walls do not enter.
  UhfModelConfig m;
  auto half = [&](double power_dbm, double tag_loss_db) {
    UhfGeometry g = at(0.05, 180);
    g.tag_loss_db = tag_loss_db;
    g.walls = 3;
    g.incidence_rad = kPi;
    double lo = 0.05;
    double hi = 20.0;
    for (int i = 0; i < 60; ++i) {
      g.distance_m = 0.5 * (lo + hi);
      (reflection_probability(m, g, power_dbm, 0.0) > 0.5 * m.reflection_p ? lo : hi) =
          g.distance_m;
    }
    return lo;
  };
  const double n10 = 10.0 * m.path_loss_exponent;
  EXPECT_NEAR(half(30.0, 0.0), m.reflection_range_m, 1e-3);
  EXPECT_NEAR(half(18.0, 0.0), m.reflection_range_m * std::pow(10.0, -12.0 / n10), 1e-3);
  EXPECT_NEAR(half(30.0, 6.0), m.reflection_range_m * std::pow(10.0, -6.0 / n10), 1e-3);
  // Shadowing adds to the margin like power; beyond the hard read range nothing.
  UhfGeometry g = at(m.reflection_range_m, 90);
  EXPECT_NEAR(reflection_probability(m, g, 30.0, 0.0), 0.5 * m.reflection_p, 1e-9);
  EXPECT_GT(reflection_probability(m, g, 30.0, 3.0), 0.99 * m.reflection_p);
  m.reflection_range_m = 50.0;
  g.distance_m = m.read_limit_m(30.0) + 0.01;
  EXPECT_EQ(reflection_probability(m, g, 30.0, 0.0), 0.0);
}

TEST(UhfModel, WallsAndFacingLowerDetection) {
  const UhfModelConfig m;
  UhfGeometry g = at(2.5, 10);
  const double open = detection_probability(m, g, 30, 0.0);
  g.walls = 1;
  EXPECT_LT(detection_probability(m, g, 30, 0.0), open);
  g.walls = 0;
  g.incidence_rad = kPi;
  EXPECT_LT(detection_probability(m, g, 30, 0.0), open);
}

TEST(UhfModel, ReadCountsFollowBinomialRounds) {
  // Chi-square of the count histogram against Binomial(rounds, p_round), several p.
  Rng rng(17);
  const int rounds = 5;
  for (const double p : {0.2, 0.6, 0.95}) {
    const double q = round_read_probability(p, rounds);
    EXPECT_NEAR(1.0 - std::pow(1.0 - q, rounds), p, 1e-12);
    constexpr int kInquiries = 20000;
    std::vector<int> histogram(rounds + 1, 0);
    for (int i = 0; i < kInquiries; ++i) ++histogram[sample_read_count(p, rounds, rng)];
    double chi2 = 0.0;
    for (int k = 0; k <= rounds; ++k) {
      const double expected = kInquiries * std::tgamma(rounds + 1) /
                              (std::tgamma(k + 1) * std::tgamma(rounds - k + 1)) * std::pow(q, k) *
                              std::pow(1.0 - q, rounds - k);
      if (expected < 5.0) continue;
      chi2 += (histogram[static_cast<std::size_t>(k)] - expected) *
              (histogram[static_cast<std::size_t>(k)] - expected) / expected;
    }
    EXPECT_LT(chi2, 20.5) << "p = " << p;  // chi-square, 5 dof, 99.9 %
    EXPECT_NEAR(1.0 - histogram[0] / double(kInquiries), p, 0.015);
  }
}

TEST(FadingField, IsUnitGaussianAndSpatiallyCorrelated) {
  const FadingField field(5, 0.15);
  Rng rng(3);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  double sum = 0.0;
  double sum2 = 0.0;
  double near_product = 0.0;
  double far_product = 0.0;
  constexpr int kSamples = 20000;
  for (int i = 0; i < kSamples; ++i) {
    const Vec2 p(u(rng), u(rng));
    const auto key = static_cast<std::uint64_t>(i % 97);
    const double v = field.value(key, p);
    sum += v;
    sum2 += v * v;
    near_product += v * field.value(key, p + Vec2(0.02, 0.0));
    far_product += v * field.value(key, p + Vec2(1.0, 0.0));
  }
  EXPECT_NEAR(sum / kSamples, 0.0, 0.05);
  EXPECT_NEAR(sum2 / kSamples, 1.0, 0.05);
  EXPECT_GT(near_product / kSamples, 0.85);        // 2 cm apart: nearly the same
  EXPECT_NEAR(far_product / kSamples, 0.0, 0.05);  // 1 m apart: independent
  EXPECT_EQ(field.value(3, Vec2(1.23, 4.56)), FadingField(5, 0.15).value(3, Vec2(1.23, 4.56)));
  EXPECT_NE(field.value(3, Vec2(1.23, 4.56)), field.value(4, Vec2(1.23, 4.56)));
}

TEST(UhfModel, BadConfigNamesField) {
  UhfModelConfig m;
  m.rounds = 0;
  try {
    m.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("uhf.model.rounds"), std::string::npos);
  }
}

DetectionTable read_laas_table(const std::filesystem::path& path) {
  std::ifstream in(path);
  DetectionTable t;
  in >> t.rows >> t.cols >> t.distance_bin_m >> t.bearing_bin_rad;
  t.p.resize(static_cast<std::size_t>(t.rows * t.cols));
  for (double& v : t.p) in >> v;
  t.check();
  return t;
}

TEST(UhfCalibration, DefaultModelFitsMeasuredTable) {
  RFIDSLAM_REQUIRE_DATASET(path, "rfid/laas_uhf_detection_polar.in");
  const DetectionTable measured = read_laas_table(path);
  const double rms = rms_difference(model_table(UhfModelConfig{}, measured), measured);
  EXPECT_LT(rms, 0.10);
  // A naive model (main lobe only, no tail or back lobe) fits clearly worse.
  UhfModelConfig naive;
  naive.tail_p = 0.0;
  naive.back_p = 0.0;
  EXPECT_GT(rms_difference(model_table(naive, measured), measured), rms + 0.02);
}

}  // namespace
}  // namespace rfidslam::sim
