// Pose tracking of one run (Kleiner et al., IROS 2006, Sec. IV, DESIGN steps 1-4): four-wheel
// odometry (or a log's odometry poses) predicts, the IMU gives the turn, a slip detector sets
// the travelled distance to zero on slip, and incremental scan matching corrects (Eq. 3-4).
// Also the tag passages the tag graph is built from: track_tag_passages().
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "rfidslam/core/gaussian.hpp"
#include "rfidslam/core/run_data.hpp"
#include "rfidslam/tracking/scan_matcher.hpp"
#include "rfidslam/tracking/slip_detector.hpp"

namespace rfidslam::tracking {

/// Odometry noise. Variances grow linearly with distance, turn or time, so that splitting a
/// step into parts gives the same covariance as the whole.
struct MotionNoise {
  double sigma_d_m_per_sqrt_m = 0.05;          ///< travelled distance: std after 1 m [m]
  double sigma_lateral_m_per_sqrt_m = 0.02;    ///< pose odometry only: sideways drift after 1 m
  double sigma_alpha_rad_per_sqrt_m = 0.05;    ///< encoder turn: std after 1 m travelled [rad]
  double sigma_alpha_rad_per_sqrt_rad = 0.1;   ///< encoder turn: std after 1 rad turned [rad]
  double sigma_imu_rad_per_sqrt_s = 0.001;     ///< IMU turn: std after 1 s [rad] (the simulated
                                               ///< gyro drifts ~1 deg in 10 min: 0.0007)
  double slip_sigma_m_per_sqrt_m = 0.5;        ///< on slip: std of the true distance after 1 m
                                               ///< of wheel travel (d itself is set to 0)
  /// White noise on each IMU yaw reading [rad] (the simulated IMU: 0.1 deg). The turn between
  /// two readings carries it twice; it telescopes over a run, so the filter's own prediction
  /// ignores it, but the odometry since a keyframe against which a scan match is checked and
  /// fused carries 2 sigma^2 of it.
  double imu_yaw_white_rad = 0.0017;
  double min_sigma_d_m = 1e-4;                 ///< floor per step (keeps Sigma_u invertible)
  double min_sigma_alpha_rad = 1e-5;
  void validate() const;
};

/// Everything the tracker does, and with which settings.
struct TrackerConfig {
  MotionNoise motion;
  ScanMatcherConfig scan_matcher;
  bool use_scan_matching = true;
  bool use_imu = true;              ///< turn from the IMU when the run has one
  /// Absolute heading: the IMU's yaw is the robot's orientation in the world frame (Kleiner's
  /// IMU is compass-referenced), so the track starts at start_pose's position with the first
  /// IMU yaw, and robots that started anywhere share the orientation of their frames. Off: the
  /// IMU's yaw is aligned with start_pose's yaw at its first reading. Without an IMU (or with
  /// use_imu off) start_pose is used as it is.
  bool heading_from_imu = false;
  /// With scan matching, the IMU's yaw is also fused as an absolute heading at each keyframe
  /// (Kleiner: the IMU is compass-referenced, its error does not accumulate), so that the
  /// incremental matches cannot walk the heading away. Its std [rad]; 0 = off.
  /// 0.005 (0.3 deg): measured best of 1, 0.5 and 0.3 deg on simulated high-noise drives.
  double imu_absolute_sigma_rad = 0.005;
  /// A scan match is rejected (odometry only) when its Mahalanobis distance squared to the
  /// odometry since the keyframe exceeds this (chi^2, 3 dof: 16.27 is the 99.9 % quantile);
  /// 0 = no gate. Both are relative to the keyframe; the odometry side is the pure odometry
  /// since it (not the fused estimate), so that matches cannot drag it away step by step.
  double match_gate_chi2 = 16.27;
  /// true: each match is fused with the pure odometry since the keyframe (matches against one
  /// map are not independent, so they are not chained); false: with the estimate that earlier
  /// matches since the keyframe already corrected (session 2; better on logs whose odometry
  /// has no calibrated noise model, see default_tracker_config of the app).
  bool fuse_match_with_odometry = true;
  /// A new keyframe also when the pure odometry since the last one has moved a keyframe
  /// distance or angle (a match lagging behind the robot cannot stop the map growing).
  bool keyframe_on_odometry_travel = true;
  bool use_slip_detector = true;    ///< needs a SlipModel; without one nothing is detected
  double track_width_scale = 1.0;   ///< effective / geometric track width (skid steering)
  double tag_passage_gap_s = 1.0;   ///< reads of one tag closer in time are one passage
  Pose2 start_pose;                 ///< where tracking starts (e.g. the first truth pose)
  Cov3 initial_cov = Cov3::Zero();  ///< covariance of the start pose
  void validate() const;            ///< throws ConfigError naming the field
};

/// The estimate at one instant (a scan, or an odometry step when there are no scans).
struct TrackedPose {
  double t_s = 0.0;
  PoseWithCovariance estimate;      ///< world frame, covariance since the start
  Cov3 cov_since_tag = Cov3::Zero();  ///< covariance accumulated since the last tag passage
  Pose2 dead_reckoning;             ///< pure encoder (or log) odometry, for comparison
};

/// What happened to one scan.
enum class ScanStatus {
  kMatched,       ///< matched and fused
  kMapStarted,    ///< first scan: starts the local map
  kSkippedFar,    ///< too many max-range readings: odometry only (Kleiner's rule)
  kRejected,      ///< match score too low or too few points
  kDisabled,      ///< scan matching switched off
};
const char* to_string(ScanStatus status);

struct ScanLogEntry {
  double t_s = 0.0;
  ScanStatus status = ScanStatus::kDisabled;
  double score = 0.0;       ///< match score (kMatched)
  double far_fraction = 0.0;
  bool keyframe = false;    ///< inserted into the local map
  /// Match diagnostics (kMatched, and kRejected by the odometry gate): time of the keyframe
  /// (or tag passage) both are relative to, the match and the pure odometry since then in that
  /// frame with their covariances, and the squared Mahalanobis distance between them.
  double keyframe_t_s = 0.0;
  PoseWithCovariance match_relative;
  PoseWithCovariance odometry_relative;
  double innovation_nis = 0.0;
  bool gated = false;       ///< rejected by the odometry gate (match_gate_chi2)
};

/// A period the slip detector flagged: distance set to zero, translation covariance inflated.
struct SlipInterval {
  double t_begin_s = 0.0;
  double t_end_s = 0.0;
  double wheel_distance_m = 0.0;  ///< distance the wheels reported and the tracker ignored
};

/// One passage over an HF floor tag: what the tag graph (Kleiner step 6) consumes.
/// The filter is reset at each passage, so `displacement_cov` is the uncertainty of the
/// motion since the previous passage alone (Kleiner's C_ij for edge (i, j)).
struct TagPassage {
  TagId tag;
  double t_s = 0.0;                    ///< middle of the reads of this passage
  std::size_t reads = 0;               ///< HF reads grouped into this passage
  PoseWithCovariance pose;             ///< tracked robot pose at t_s, covariance since start
  std::optional<TagId> previous_tag;   ///< tag of the previous passage (nullopt for the first)
  /// Robot pose at this passage minus the one at the previous passage, world frame
  /// (x, y, wrapped yaw); zero for the first passage.
  Vec3 displacement = Vec3::Zero();
  Cov3 displacement_cov = Cov3::Zero();  ///< covariance of displacement (zero for the first)
};

/// Groups HF reads into passages: reads of the same tag with gaps below gap_s.
struct TagReadGroup {
  TagId tag;
  double t_first_s = 0.0;
  double t_last_s = 0.0;
  std::size_t reads = 0;
  double t_mid_s() const { return 0.5 * (t_first_s + t_last_s); }
};
std::vector<TagReadGroup> group_tag_reads(const std::vector<HfTagRead>& reads, double gap_s);

struct TrackResult {
  std::vector<TrackedPose> poses;    ///< one per scan; per odometry step without scans
  std::vector<ScanLogEntry> scans;
  std::vector<SlipInterval> slips;
  std::vector<TagPassage> tag_passages;
  std::string odometry_source;       ///< "wheel_ticks" or "odometry_poses"
  std::string orientation_source;    ///< "imu", "imu_absolute", "encoders" or "odometry_poses"
  Pose2 start_pose;                  ///< where the track started (see heading_from_imu)
  std::size_t count(ScanStatus status) const;
};

/// Tracks a run. Uses run.wheel_ticks (with run.info.robot_description) when present, else
/// run.odometry. slip_model may be null (no slip detection). Throws std::invalid_argument for a
/// run without odometry or with streams whose times are not finite or go backwards.
TrackResult track(const Run& run, const TrackerConfig& config, const SlipModel* slip_model = nullptr);

/// The tag passages of a run, tracked with `config`: pose at each passage and the relative
/// displacement and covariance since the previous one. Same as track(...).tag_passages.
std::vector<TagPassage> track_tag_passages(const Run& run, const TrackerConfig& config,
                                           const SlipModel* slip_model = nullptr);

}  // namespace rfidslam::tracking
