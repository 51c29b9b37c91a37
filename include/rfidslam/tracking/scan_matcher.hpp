// Incremental scan matching against a local map of the last n keyframe scans (Kleiner et al.,
// IROS 2006, Sec. IV): a smoothed likelihood field over the map's points, a coarse-to-fine
// correlative search (Olson, "Real-time correlative scan matching", ICRA 2009: a max-pooled
// coarse grid bounds the scores of the fine poses under it, so branch and bound finds the
// best pose of the search window exactly), then Gauss-Newton on the bilinearly interpolated
// field (Kohlbrecher et al., "A flexible and scalable SLAM system", Hector SLAM, 2011), with
// the covariance of the match covering both the Gauss-Newton Hessian's and the one of the
// likelihood over the search lattice (Olson 2009).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "rfidslam/core/angle.hpp"
#include "rfidslam/core/gaussian.hpp"
#include "rfidslam/core/grid_map.hpp"
#include "rfidslam/core/run_data.hpp"

namespace rfidslam::tracking {

/// Settings of the scan matcher and its local map.
struct ScanMatcherConfig {
  double resolution_m = 0.05;             ///< likelihood-field cell size
  double likelihood_sigma_m = 0.05;       ///< smoothing of the field around map points
  std::size_t window_keyframes = 40;      ///< n: keyframe scans in the local map
  double keyframe_distance_m = 0.25;      ///< new keyframe after this travel ...
  double keyframe_angle_rad = deg_to_rad(10.0);  ///< ... or this turn
  double search_linear_m = 0.2;           ///< correlative window: +- this in x and y
  double search_angular_rad = deg_to_rad(6.0);  ///< and +- this in yaw
  /// With a prior covariance (the tracker's motion since the keyframe), the window is first
  /// narrowed to +- window_sigmas standard deviations (Olson 2009 sizes it from the prior) and
  /// widened to the full window above only when the best pose lies on the narrow window's edge
  /// or the match is rejected. 0: always the full window.
  double window_sigmas = 3.0;
  double min_search_linear_m = 0.1;             ///< narrowest window: +- this in x and y
  double min_search_angular_rad = deg_to_rad(1.5);  ///< and +- this in yaw
  int coarse_factor = 4;                  ///< coarse cells per fine cell side (branch and bound)
  double min_range_m = 0.05;              ///< closer returns are dropped
  double max_range_m = 0.0;               ///< beams at or beyond read "far"; 0: scan's range_max_m
  /// Skip scans with more far beams than this share (Kleiner's rule; he skipped above 140 of
  /// 682). Since matches are checked against the odometry (TrackerConfig::match_gate_chi2),
  /// 140/682 skipped a third of the simulated 4 m scans for nothing: 0.6 keeps the rule for
  /// nearly empty scans only (docs/tracking.md, "Why scan matching did not help").
  double max_far_fraction = 0.6;
  double max_point_range_m = 30.0;        ///< returns beyond are not used (bounds the map size)
  /// Points within this of the laser's range limit go into the map but are not matched: the
  /// map, built from scans up to the limit a keyframe behind, does not reach as far ahead as
  /// they do, and the matcher would pull the pose back to fit them (a lag in corridors).
  double match_range_margin_m = 0.5;
  double point_spacing_m = 0.02;          ///< scan points are thinned to this spacing
  std::size_t min_points = 20;            ///< fewer usable points: no match
  std::size_t max_search_points = 150;    ///< the correlative search uses at most this many
                                          ///< points (evenly strided)
  std::size_t max_refine_points = 250;    ///< refinement and score: at most this many
  int max_iterations = 10;                ///< Gauss-Newton iterations
  double min_score = 0.35;                ///< mean likelihood of an accepted match, in [0, 1]
  double covariance_scale = 1.0;          ///< inflation of the match covariance (beam correlation)
  /// The match's covariance covers the lattice's (lattice_covariance: the likelihood over the
  /// search window, large along a corridor and for several optima) as well as the Hessian's;
  /// false: the Hessian's alone (the Gauss-Newton curvature at the optimum).
  bool cover_with_lattice = false;
  /// A scan point is scored only against map points whose surface normal (surface_normals,
  /// turned towards the robot that saw it; world frame) points about the same way as its own:
  /// the back of a wall, first seen when the robot has passed a door, must not fit the front
  /// face that the keyframes behind the wall mapped (that pulls the scan back by the wall's
  /// thickness; docs/tags.md, session 9). Normals are compared in kNormalSectors sectors of
  /// 45 deg: with m = round(limit / 45 deg), normals whose sectors lie at most m apart match,
  /// so pairs less than m x 45 deg apart always match and pairs (m + 1) x 45 deg or more apart
  /// never. pi (m = 4): off, every map point matches every scan point. Off by default: on the
  /// simulated 1240 m^2 building it halves the matches' NEES and removes their lag, but leaves
  /// the corrected error where it was, costs ~20-30 % tracking time, and on the Intel log's
  /// sparse 180-beam scans its normals are too rough (relation error 0.182 -> 0.287 m).
  double normal_angle_limit_rad = kPi;
  double min_sigma_xy_m = 0.01;           ///< floor of the match's standard deviations
  double min_sigma_yaw_rad = deg_to_rad(0.3);
  /// Throws ConfigError naming the bad field.
  void validate() const;
};

/// Surface normals (directions, world frame) are compared in this many sectors of 45 deg.
inline constexpr int kNormalSectors = 8;
/// A direction's sector as a bit (1 << sector).
std::uint8_t normal_sector_bit(double angle_rad);
/// The sectors (bits) at most `sectors_apart` from a direction's own; all eight from 4.
std::uint8_t compatible_normal_sectors(double angle_rad, int sectors_apart);
/// The config's normal_angle_limit_rad as the sectors a compatible pair may lie apart (0..4).
int normal_sectors_apart(const ScanMatcherConfig& config);
/// The direction [rad] of each scan point's surface normal in the robot frame, turned towards
/// the robot's origin: perpendicular to the chord between its farthest neighbours in scan order
/// (up to 4 on each side, within 0.15 m of it). NaN for a point without such a neighbour.
std::vector<double> surface_normals(const std::vector<Vec2>& points_robot);

/// A scan converted to points in the robot frame, thinned, with its far-beam count.
struct ScanPoints {
  std::vector<Vec2> points;     ///< robot frame [m]
  std::size_t beams = 0;
  std::size_t far_beams = 0;    ///< at or beyond the max range (no return)
  double max_point_range_m = 0.0;  ///< largest range among the points
  double range_limit_m = 0.0;      ///< the range at or beyond which beams read far
  /// The points whose range (from the laser) lies below `range_m`, for matching.
  std::vector<Vec2> points_within(double range_m, const Pose2& T_robot_laser) const;
  double far_fraction() const { return beams == 0 ? 1.0 : double(far_beams) / double(beams); }
};

/// Throws std::invalid_argument for NaN ranges or a non-positive angle increment, naming them.
ScanPoints scan_points(const LaserScan& scan, const Pose2& T_robot_laser,
                       const ScanMatcherConfig& config);

/// Margin [m] a likelihood field keeps around its map points so that every pose of the search
/// window, with the scan's spread and the coarse levels, stays inside it.
double field_margin_m(const ScanMatcherConfig& config);

/// A smoothed likelihood field over points: value exp(-d^2 / 2 sigma^2) of the distance d to
/// the nearest point (in [0, 1]), and a max-pooled copy for the correlative bound. Each cell
/// also keeps the sector of its nearest point's surface normal (normal_sector_bit), so that a
/// lookup can ignore cells whose nearest point lies on a surface facing another way
/// (ScanMatcherConfig::normal_angle_limit_rad).
class LikelihoodField {
 public:
  /// Field covering the points plus `margin_m`. normal_bits: one normal_sector_bit per point
  /// (kAllNormalSectors: unknown), or empty (no normals: every lookup matches).
  LikelihoodField(const std::vector<Vec2>& points_world, double resolution_m, double sigma_m,
                  double margin_m, int coarse_factor,
                  const std::vector<std::uint8_t>& normal_bits = {});

  const MapLimits& limits() const { return fine_.limits(); }
  /// Cell value; 0 outside the grid.
  float cell(int x, int y) const {
    if (x < 0 || y < 0 || x >= fine_.width() || y >= fine_.height()) return 0.0f;
    return fine_.data()[index(x, y)];
  }
  /// Cell value for a point whose normal may match the sectors `compatible`
  /// (compatible_normal_sectors): 0 when the cell's nearest map point's normal lies in none of
  /// them, or outside the grid.
  float cell(int x, int y, std::uint8_t compatible) const {
    if (x < 0 || y < 0 || x >= fine_.width() || y >= fine_.height()) return 0.0f;
    const std::size_t i = index(x, y);
    if (compatible == kAllNormalSectors || normal_bits_.empty()) return fine_.data()[i];
    return (normal_bits_[i] & compatible) != 0 ? fine_.data()[i] : 0.0f;
  }
  /// Upper bound of cell(x + i, y + j) over 0 <= i, j < coarse_factor; 0 outside.
  float coarse_cell(int x, int y) const {
    if (x >= 0 && y >= 0 && x < coarse_.width() && y < coarse_.height()) {
      return coarse_.data()[static_cast<std::size_t>(y) * static_cast<std::size_t>(coarse_.width()) +
                            static_cast<std::size_t>(x)];
    }
    return coarse_cell_outside(x, y);
  }
  /// Bilinear interpolation at a world point, with its gradient [1/m].
  double interpolate(const Vec2& p, Vec2* gradient = nullptr) const {
    return interpolate(p, kAllNormalSectors, gradient);
  }
  /// The same over the cells whose normal lies in the sectors `compatible` (the others count 0).
  double interpolate(const Vec2& p, std::uint8_t compatible, Vec2* gradient = nullptr) const {
    // Continuous cell coordinates relative to cell centres.
    const double gx = (p.x() - origin_x_) * inv_resolution_ - 0.5;
    const double gy = (p.y() - origin_y_) * inv_resolution_ - 0.5;
    const double x0f = std::floor(gx);
    const double y0f = std::floor(gy);
    const double fx = gx - x0f;
    const double fy = gy - y0f;
    const int x0 = static_cast<int>(x0f);
    const int y0 = static_cast<int>(y0f);
    double v00, v10, v01, v11;
    if (x0 >= 0 && y0 >= 0 && x0 + 1 < fine_.width() && y0 + 1 < fine_.height()) {
      const float* row = fine_.data().data() + static_cast<std::size_t>(y0) * static_cast<std::size_t>(fine_.width()) +
                         static_cast<std::size_t>(x0);
      v00 = row[0];
      v10 = row[1];
      v01 = row[fine_.width()];
      v11 = row[fine_.width() + 1];
      if (compatible != kAllNormalSectors && !normal_bits_.empty()) {
        const std::uint8_t* bits = normal_bits_.data() + index(x0, y0);
        const auto w = static_cast<std::size_t>(fine_.width());
        v00 = (bits[0] & compatible) != 0 ? v00 : 0.0;
        v10 = (bits[1] & compatible) != 0 ? v10 : 0.0;
        v01 = (bits[w] & compatible) != 0 ? v01 : 0.0;
        v11 = (bits[w + 1] & compatible) != 0 ? v11 : 0.0;
      }
    } else {
      v00 = cell(x0, y0, compatible);
      v10 = cell(x0 + 1, y0, compatible);
      v01 = cell(x0, y0 + 1, compatible);
      v11 = cell(x0 + 1, y0 + 1, compatible);
    }
    if (gradient != nullptr) {
      gradient->x() = ((v10 - v00) * (1.0 - fy) + (v11 - v01) * fy) * inv_resolution_;
      gradient->y() = ((v01 - v00) * (1.0 - fx) + (v11 - v10) * fx) * inv_resolution_;
    }
    return (v00 * (1.0 - fx) + v10 * fx) * (1.0 - fy) + (v01 * (1.0 - fx) + v11 * fx) * fy;
  }
  int coarse_factor() const { return coarse_factor_; }

  static constexpr std::uint8_t kAllNormalSectors = 0xFF;

 private:
  float coarse_cell_outside(int x, int y) const;  // windows reaching beyond the grid
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(fine_.width()) +
           static_cast<std::size_t>(x);
  }

  GridMap<float> fine_;
  // Per fine cell: its nearest point's normal_sector_bit; empty when built without normals
  // (every lookup matches, and the field costs what it did before normals).
  std::vector<std::uint8_t> normal_bits_;
  GridMap<float> coarse_;
  int coarse_factor_ = 1;
  double origin_x_ = 0.0;
  double origin_y_ = 0.0;
  double inv_resolution_ = 1.0;
};

/// Result of matching one scan.
struct ScanMatch {
  PoseWithCovariance pose;        ///< world pose of the robot and its covariance
  double score = 0.0;             ///< mean likelihood of the points at the pose, [0, 1]
  double correlative_score = 0.0; ///< best score of the correlative search
  int iterations = 0;             ///< Gauss-Newton iterations run
  Cov3 hessian_cov = Cov3::Zero(); ///< inverse Hessian at the optimum (no floors, no scale)
  Cov3 lattice_cov = Cov3::Zero(); ///< lattice_covariance over its window (cover_with_lattice)
};

/// Exhaustive correlative search of the window around `guess` (every lattice pose scored):
/// the oracle for the branch and bound in match_scan. Returns the best pose and its score.
std::pair<Pose2, double> correlative_search_brute_force(const LikelihoodField& field,
                                                        const std::vector<Vec2>& points_robot,
                                                        const Pose2& guess,
                                                        const ScanMatcherConfig& config);

/// Covariance of a match from the likelihood over the whole search lattice (Olson, "Real-time
/// correlative scan matching", ICRA 2009, Sec. III-D): every lattice pose T of the window around
/// `guess` gets p(T) proportional to exp(-information_per_cost / 2 (C(T) - C_min)), C the cost
/// sum (1 - M(T p_i))^2 of the points (the likelihood whose curvature is the Hessian covariance);
/// returns sum p T T^T / s - u u^T / s^2 (s = sum p, u = sum p T), T as offsets from the guess.
/// Unlike the Hessian at the optimum it is large along a corridor and across several optima.
Cov3 lattice_covariance(const LikelihoodField& field, const std::vector<Vec2>& points_robot,
                        const Pose2& guess, const ScanMatcherConfig& config,
                        double information_per_cost);

/// A cover of two covariances: in the frame where `a` is the identity, every eigenvalue of `b`
/// below 1 is raised to 1, so the result is at least `a` and at least `b` in every direction,
/// and is `a` when `b` is smaller everywhere (and `b` when it is larger everywhere).
Cov3 covering(const Cov3& a, const Cov3& b);

/// Branch-and-bound correlative search (same result as the brute-force oracle).
std::pair<Pose2, double> correlative_search(const LikelihoodField& field,
                                            const std::vector<Vec2>& points_robot,
                                            const Pose2& guess, const ScanMatcherConfig& config);

/// Correlative search then Gauss-Newton refinement; nullopt when the score stays below
/// config.min_score or there are too few points. With prior_cov (covariance of the guess
/// relative to the map), the search window is narrowed to it first (see window_sigmas).
std::optional<ScanMatch> match_scan(const LikelihoodField& field,
                                    const std::vector<Vec2>& points_robot, const Pose2& guess,
                                    const ScanMatcherConfig& config,
                                    const Cov3* prior_cov = nullptr);

/// The local map: the last n keyframe scans, their likelihood field rebuilt on insertion.
class ScanMatcher {
 public:
  explicit ScanMatcher(const ScanMatcherConfig& config);

  /// Matches points (robot frame) against the map; nullopt if the map is empty or the match
  /// is rejected. prior_cov: uncertainty of the guess relative to the map (narrows the search).
  std::optional<ScanMatch> match(const std::vector<Vec2>& points_robot, const Pose2& guess,
                                 const Cov3* prior_cov = nullptr) const;
  /// True when `pose` is far enough from the last keyframe for a new one.
  bool wants_keyframe(const Pose2& pose) const;
  /// Adds a keyframe scan at `pose` (dropping the oldest beyond n) and rebuilds the field.
  void insert(const std::vector<Vec2>& points_robot, const Pose2& pose);
  bool empty() const { return keyframes_.empty(); }
  /// Forgets the map (e.g. after odometry drifted beyond the search window).
  void clear();
  /// Pose of the newest keyframe; throws std::logic_error if the map is empty.
  const Pose2& last_keyframe_pose() const;
  /// Points of the map in the world frame.
  std::vector<Vec2> map_points() const;
  const ScanMatcherConfig& config() const { return config_; }

 private:
  struct Keyframe {
    Pose2 pose;
    std::vector<Vec2> points_world;
    std::vector<std::uint8_t> normal_bits;  // normal_sector_bit of each point's normal
  };
  std::vector<std::uint8_t> map_normal_bits() const;  // in map_points() order
  ScanMatcherConfig config_;
  std::deque<Keyframe> keyframes_;
  std::optional<LikelihoodField> field_;
};

}  // namespace rfidslam::tracking
