// UHF RFID detection model: the probability that one antenna detects one passive tag in one
// inquiry, from distance and bearing to the antenna's boresight, tag facing, walls crossed,
// transmit power and a per-tag, per-place fading field that is stable over time; and the
// per-inquiry detection counts of Gen2 inventory rounds.
//
// Link margin [dB] of a lobe with range r(theta) at reference power:
//   m = 10 n log10(r(theta) / d) + (P - P_ref) + fading - walls * L_wall - L_face(psi) - L_tag
// and the lobe detects with probability p_lobe * logistic(m / edge_db). Lobes:
//   main  r = R0 (a + (1 - a) cos theta), p = p_max        (cardioid, Vorst/LAAS antennas)
//   tail  r = R_tail, p = p_tail cos(theta)^k for theta < 90 deg   (the noisy far field)
//   back  r = R_back, p = p_back for theta > 90 deg              (back lobe)
// combined as independent chances: p = 1 - prod (1 - p_lobe), and 0 beyond a hard read range
// (10 m at full power, Vorst 2010) scaled with power like the lobes. The fading is the sum of a
// small-scale field per tag and antenna and a large-scale shadowing field per antenna (shared by
// every tag that antenna reads from a place). Reflections close the same link budget over an
// indirect path: any bearing, no walls, range R_refl for a tag without mounting loss. Sources and
// the fit against the measured LAAS table are in docs/simulation.md.
#pragma once

#include <cstdint>

#include "rfidslam/core/random.hpp"
#include "rfidslam/core/types.hpp"

namespace rfidslam::sim {

/// Parameters of the detection model (defaults: fit to datasets/rfid, see docs/simulation.md).
struct UhfModelConfig {
  double reference_power_dbm = 30.0;   ///< power at which the ranges below hold (1 W)
  double main_range_m = 4.10;          ///< R0: main-lobe range on boresight [m]
  double cardioid_a = 0.304;           ///< a in R0 (a + (1 - a) cos theta) [-]
  double p_max = 1.0;                  ///< detection probability well inside the main lobe [-]
  double tail_range_m = 9.69;          ///< range of the far tail on boresight [m]
  double tail_p = 0.929;               ///< detection probability in the far tail [-]
  double tail_cos_exponent = 4.87;     ///< k: the tail narrows as cos(theta)^k [-]
  double back_range_m = 1.25;          ///< range of the back lobe [m]
  double back_p = 0.494;               ///< detection probability in the back lobe [-]
  double max_range_m = 10.0;           ///< no reads beyond this at reference power [m]
  double path_loss_exponent = 2.8;     ///< n: range scales by 10^(dP / (10 n)) [-]
  double edge_db = 0.10;               ///< softness of each lobe's edge, logistic scale [dB]
  double fading_sigma_db = 4.0;        ///< small-scale fading per tag, antenna, place, std [dB]
  double fading_correlation_m = 0.15;  ///< correlation length of the fading field [m]
  double shadowing_sigma_db = 8.0;     ///< large-scale shadowing per antenna and place, std [dB]
  double shadowing_correlation_m = 3.0;  ///< correlation length of the shadowing field [m]
  double wall_loss_db = 14.0;          ///< attenuation per wall or shelf crossed [dB]
  double facing_loss_db = 20.0;        ///< loss when the antenna is right behind the tag [dB]
  double mounting_loss_db = 25.0;      ///< mean per-tag loss from mounting (detuning) [dB]
  double mounting_sigma_db = 12.0;     ///< its spread between tags, std (loss clamped >= 0) [dB]
  double reflection_p = 0.02;          ///< chance of a reflection path per tag and inquiry [-]
  double reflection_range_m = 5.0;     ///< its range for a loss-free tag at reference power [m]
  int rounds = 5;                      ///< Gen2 inventory rounds per antenna per inquiry
  /// Throws ConfigError naming the bad field.
  void validate() const;
  /// Hard read range at this power: max_range_m scaled by 10^(dP / (10 n)) [m].
  double read_limit_m(double power_dbm) const;
  /// No tag farther than this is ever read, reflections included (for the spatial index) [m].
  double max_read_range_m(double power_dbm) const;
  /// Total fading spread: small-scale and shadowing combined, std [dB].
  double total_fading_sigma_db() const;
};

/// Where a tag is as seen from one antenna.
struct UhfGeometry {
  double distance_m = 0.0;
  double bearing_rad = 0.0;    ///< angle between the boresight and the direction to the tag
  double incidence_rad = 0.0;  ///< angle between the tag's facing and the direction to the antenna
  int walls = 0;               ///< walls and shelves crossed
  double tag_loss_db = 0.0;    ///< the tag's own mounting loss [dB]
};

/// Probability that the antenna detects the tag at least once in one inquiry, for a given
/// fading value [dB]. Does not include reflections.
double detection_probability(const UhfModelConfig& model,
                             const UhfGeometry& geometry,
                             double power_dbm,
                             double fading_db);

/// Probability that the antenna reads the tag through a reflection in one inquiry (only tried
/// when the direct path did not read it): reflection_p while the reflected path's margin
///   10 n log10(R_refl / d) + (P - P_ref) + shadowing - L_tag
/// is positive (logistic edge as the lobes), 0 beyond the hard read range. Bearing, facing and
/// walls do not enter (the wave arrives from the reflector, around the walls).
double reflection_probability(const UhfModelConfig& model,
                              const UhfGeometry& geometry,
                              double power_dbm,
                              double shadowing_db);

/// detection_probability averaged over the fading distribution N(0, total_fading_sigma_db^2)
/// (Gauss-Hermite quadrature): what a table measured over many places shows.
double mean_detection_probability(const UhfModelConfig& model,
                                  const UhfGeometry& geometry,
                                  double power_dbm);

/// Probability that one Gen2 round reads the tag, given the per-inquiry probability p:
/// 1 - (1 - p)^(1 / rounds).
double round_read_probability(double p_inquiry, int rounds);

/// Number of reads in one inquiry: Binomial(rounds, round_read_probability(p, rounds)), so that
/// P(count > 0) = p.
std::uint32_t sample_read_count(double p_inquiry, int rounds, Rng& rng);

/// A stationary Gaussian random field over the plane, one independent field per key, with unit
/// variance everywhere: hashed-lattice value noise (lattice spacing = correlation length,
/// smooth-step interpolation, normalised by the weights' norm). Deterministic in (seed, key, p).
class FadingField {
 public:
  /// Throws std::invalid_argument for a non-positive correlation length.
  FadingField(std::uint64_t seed, double correlation_m);
  /// Field value ~ N(0, 1) at p for field `key` (e.g. a hash of tag id and antenna).
  double value(std::uint64_t key, const Vec2& p) const;

 private:
  double lattice_gaussian(std::uint64_t key, std::int64_t i, std::int64_t j) const;
  std::uint64_t seed_;
  double inverse_spacing_;
};

}  // namespace rfidslam::sim
