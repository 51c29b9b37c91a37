// Incremental scan matching against a local map of the last n keyframe scans (Kleiner et al.,
// IROS 2006, Sec. IV): a smoothed likelihood field over the map's points, a coarse-to-fine
// correlative search (Olson, "Real-time correlative scan matching", ICRA 2009: a max-pooled
// coarse grid bounds the scores of the fine poses under it, so branch and bound finds the
// best pose of the search window exactly), then Gauss-Newton on the bilinearly interpolated
// field (Kohlbrecher et al., "A flexible and scalable SLAM system", Hector SLAM, 2011), with
// the covariance of the match from the Gauss-Newton Hessian.
#pragma once

#include <cstddef>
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
  int coarse_factor = 4;                  ///< coarse cells per fine cell side (branch and bound)
  double min_range_m = 0.05;              ///< closer returns are dropped
  double max_range_m = 0.0;               ///< beams at or beyond read "far"; 0: scan's range_max_m
  double max_far_fraction = 140.0 / 682.0;  ///< skip scans with more far beams (Kleiner: 140)
  double max_point_range_m = 30.0;        ///< returns beyond are not used (bounds the map size)
  double point_spacing_m = 0.02;          ///< scan points are thinned to this spacing
  std::size_t min_points = 20;            ///< fewer usable points: no match
  std::size_t max_search_points = 150;    ///< the correlative search uses at most this many
                                          ///< points (evenly strided); refinement uses all
  int max_iterations = 10;                ///< Gauss-Newton iterations
  double min_score = 0.35;                ///< mean likelihood of an accepted match, in [0, 1]
  double covariance_scale = 1.0;          ///< inflation of the Hessian covariance (beam correlation)
  double min_sigma_xy_m = 0.01;           ///< floor of the match's standard deviations
  double min_sigma_yaw_rad = deg_to_rad(0.3);
  /// Throws ConfigError naming the bad field.
  void validate() const;
};

/// A scan converted to points in the robot frame, thinned, with its far-beam count.
struct ScanPoints {
  std::vector<Vec2> points;     ///< robot frame [m]
  std::size_t beams = 0;
  std::size_t far_beams = 0;    ///< at or beyond the max range (no return)
  double max_point_range_m = 0.0;  ///< largest range among the points
  double far_fraction() const { return beams == 0 ? 1.0 : double(far_beams) / double(beams); }
};

/// Throws std::invalid_argument for NaN ranges or a non-positive angle increment, naming them.
ScanPoints scan_points(const LaserScan& scan, const Pose2& T_robot_laser,
                       const ScanMatcherConfig& config);

/// A smoothed likelihood field over points: value exp(-d^2 / 2 sigma^2) of the distance d to
/// the nearest point (in [0, 1]), and a max-pooled copy for the correlative bound.
class LikelihoodField {
 public:
  /// Field covering the points plus `margin_m`.
  LikelihoodField(const std::vector<Vec2>& points_world, double resolution_m, double sigma_m,
                  double margin_m, int coarse_factor);

  const MapLimits& limits() const { return fine_.limits(); }
  /// Cell value; 0 outside the grid.
  float cell(int x, int y) const;
  /// Upper bound of cell(x + i, y + j) over 0 <= i, j < coarse_factor; 0 outside.
  float coarse_cell(int x, int y) const;
  /// Bilinear interpolation at a world point, with its gradient [1/m].
  double interpolate(const Vec2& p, Vec2* gradient = nullptr) const;
  int coarse_factor() const { return coarse_factor_; }

 private:
  GridMap<float> fine_;
  GridMap<float> coarse_;
  int coarse_factor_ = 1;
};

/// Result of matching one scan.
struct ScanMatch {
  PoseWithCovariance pose;        ///< world pose of the robot and its covariance
  double score = 0.0;             ///< mean likelihood of the points at the pose, [0, 1]
  double correlative_score = 0.0; ///< best score of the correlative search
  int iterations = 0;             ///< Gauss-Newton iterations run
};

/// Exhaustive correlative search of the window around `guess` (every lattice pose scored):
/// the oracle for the branch and bound in match_scan. Returns the best pose and its score.
std::pair<Pose2, double> correlative_search_brute_force(const LikelihoodField& field,
                                                        const std::vector<Vec2>& points_robot,
                                                        const Pose2& guess,
                                                        const ScanMatcherConfig& config);

/// Branch-and-bound correlative search (same result as the brute-force oracle).
std::pair<Pose2, double> correlative_search(const LikelihoodField& field,
                                            const std::vector<Vec2>& points_robot,
                                            const Pose2& guess, const ScanMatcherConfig& config);

/// Correlative search then Gauss-Newton refinement; nullopt when the score stays below
/// config.min_score or there are too few points.
std::optional<ScanMatch> match_scan(const LikelihoodField& field,
                                    const std::vector<Vec2>& points_robot, const Pose2& guess,
                                    const ScanMatcherConfig& config);

/// The local map: the last n keyframe scans, their likelihood field rebuilt on insertion.
class ScanMatcher {
 public:
  explicit ScanMatcher(const ScanMatcherConfig& config);

  /// Matches points (robot frame) against the map; nullopt if the map is empty or the match
  /// is rejected.
  std::optional<ScanMatch> match(const std::vector<Vec2>& points_robot, const Pose2& guess) const;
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
  };
  ScanMatcherConfig config_;
  std::deque<Keyframe> keyframes_;
  std::optional<LikelihoodField> field_;
};

}  // namespace rfidslam::tracking
