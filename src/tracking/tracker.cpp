#include "rfidslam/tracking/tracker.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/tracking/pose_filter.hpp"
#include "imu_yaw.hpp"

namespace rfidslam::tracking {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// One odometry increment between t0 and t1: encoder (d, alpha) or a log's relative pose.
struct Increment {
  double t0 = 0.0;
  double t1 = 0.0;
  bool from_pose = false;
  double d = 0.0;             // encoders: travelled distance [m]
  double alpha = 0.0;         // encoders: turn [rad]
  Pose2 motion;               // pose odometry: motion in the start frame
  bool slip = false;          // slip detector's verdict for this increment
};

template <typename T>
void require_sorted(const std::vector<T>& stream, const char* name) {
  for (std::size_t i = 0; i < stream.size(); ++i) {
    if (!std::isfinite(stream[i].t_s)) {
      throw std::invalid_argument(std::string(name) + ": record " + std::to_string(i) +
                                  ": time not finite");
    }
    if (i > 0 && stream[i].t_s < stream[i - 1].t_s) {
      throw std::invalid_argument(std::string(name) + ": record " + std::to_string(i) +
                                  ": time goes backwards (" + std::to_string(stream[i].t_s) +
                                  " s after " + std::to_string(stream[i - 1].t_s) + " s)");
    }
  }
}

std::vector<Increment> wheel_increments(const Run& run, const TrackerConfig& config,
                                        const SlipModel* model) {
  const RobotDescription& robot = run.info.robot_description;
  const std::vector<OdometryStep> steps =
      wheel_odometry_steps(run.wheel_ticks, robot, config.track_width_scale);
  std::vector<SlipFeatures> features;
  const bool detect = config.use_slip_detector && model != nullptr;
  if (detect) {
    if (model->uses_imu() && run.imu.size() < 2) {
      throw std::invalid_argument(
          "track: the slip model uses the IMU's features (model version 2), but the run has no IMU "
          "readings; use a model trained without an IMU");
    }
    features = slip_features(run.wheel_ticks, run.imu, robot, model->window_s);
  }
  std::vector<Increment> out;
  out.reserve(steps.size());
  for (std::size_t i = 0; i < steps.size(); ++i) {
    Increment inc{.t0 = steps[i].t0_s, .t1 = steps[i].t1_s, .d = steps[i].d_m,
                  .alpha = steps[i].alpha_rad};
    inc.slip = detect && model->is_slip(features[i]);
    out.push_back(inc);
  }
  return out;
}

std::vector<Increment> pose_increments(const std::vector<StampedPose>& odometry) {
  std::vector<Increment> out;
  for (std::size_t i = 1; i < odometry.size(); ++i) {
    out.push_back({.t0 = odometry[i - 1].t_s, .t1 = odometry[i].t_s, .from_pose = true,
                   .motion = odometry[i - 1].pose.between(odometry[i].pose)});
  }
  return out;
}

bool uses_imu(const Run& run, const TrackerConfig& config) { return config.use_imu && run.imu.size() >= 2; }

// Where tracking starts: start_pose, with the first IMU yaw as heading when the IMU's heading
// is absolute (TrackerConfig::heading_from_imu).
Pose2 start_pose(const Run& run, const TrackerConfig& config) {
  if (!config.heading_from_imu || !uses_imu(run, config)) return config.start_pose;
  return {config.start_pose.translation(), run.imu.front().yaw_rad};
}

class Tracker {
 public:
  Tracker(const Run& run, const TrackerConfig& config)
      : run_(run), config_(config), matcher_(config.scan_matcher),
        start_(start_pose(run, config)), filter_(PoseWithCovariance{start_, config.initial_cov}),
        imu_(run.imu), use_imu_(uses_imu(run, config)), dead_reckoning_(start_) {
    result_.start_pose = start_;
  }

  // Applies the part [from, to] of an increment.
  void advance(const Increment& inc, double from, double to) {
    const double f = inc.t1 > inc.t0 ? (to - from) / (inc.t1 - inc.t0) : 1.0;
    if (inc.from_pose) {
      advance_pose(inc, f, from, to);
    } else {
      advance_encoders(inc, f, from, to);
    }
  }

  void on_scan(const LaserScan& scan) {
    ScanLogEntry entry{.t_s = scan.t_s};
    if (config_.use_scan_matching) match_scan(scan, entry);
    result_.scans.push_back(entry);
    record(scan.t_s);
  }

  void on_tag(const TagReadGroup& group) {
    TagPassage p{.tag = group.tag, .t_s = group.t_mid_s(), .reads = group.reads};
    p.pose = filter_.estimate();
    if (!result_.tag_passages.empty()) {
      const TagPassage& prev = result_.tag_passages.back();
      p.previous_tag = prev.tag;
      p.displacement = p.pose.pose.vector() - prev.pose.pose.vector();
      p.displacement.z() = wrap_angle(p.displacement.z());
      p.displacement_cov = filter_.covariance_since_tag();
    }
    result_.tag_passages.push_back(p);
    filter_.reset_tag();
    restart_odometry(group.t_mid_s());
  }

  void record(double t) {
    const PoseWithCovariance e = filter_.estimate();
    result_.poses.push_back({.t_s = t, .estimate = e, .cov_since_tag = filter_.covariance_since_tag(),
                             .dead_reckoning = dead_reckoning_});
  }

  TrackResult finish(std::string odometry_source) {
    result_.odometry_source = std::move(odometry_source);
    result_.orientation_source = use_imu_ ? (config_.heading_from_imu ? "imu_absolute" : "imu")
                                 : result_.odometry_source == "wheel_ticks" ? "encoders"
                                                                            : "odometry_poses";
    return std::move(result_);
  }

 private:
  double imu_turn(double from, double to) { return wrap_angle(imu_.at(to) - imu_.at(from)); }

  void advance_encoders(const Increment& inc, double f, double from, double to) {
    const MotionNoise& n = config_.motion;
    const double d = f * inc.d;
    const double alpha_enc = f * inc.alpha;
    dead_reckoning_ = dead_reckoning_ * Pose2(d, 0.0, alpha_enc);  // Eq. 1 as a composition
    double var_d = n.sigma_d_m_per_sqrt_m * n.sigma_d_m_per_sqrt_m * std::abs(d) +
                   n.min_sigma_d_m * n.min_sigma_d_m;
    double alpha = alpha_enc;
    double var_alpha = n.min_sigma_alpha_rad * n.min_sigma_alpha_rad;
    if (use_imu_) {
      alpha = imu_turn(from, to);
      var_alpha += n.sigma_imu_rad_per_sqrt_s * n.sigma_imu_rad_per_sqrt_s * std::max(0.0, to - from);
    } else {
      var_alpha += n.sigma_alpha_rad_per_sqrt_m * n.sigma_alpha_rad_per_sqrt_m * std::abs(d) +
                   n.sigma_alpha_rad_per_sqrt_rad * n.sigma_alpha_rad_per_sqrt_rad * std::abs(alpha);
    }
    double d_used = d;
    if (inc.slip) {
      // Kleiner: on slip the travelled distance is set to zero and Sigma_u inflated.
      d_used = 0.0;
      const double s2 = n.slip_sigma_m_per_sqrt_m * n.slip_sigma_m_per_sqrt_m;
      var_d += s2 * std::abs(d);
      // Without the IMU the encoders' turn is as unreliable as their distance.
      if (!use_imu_) var_alpha += s2 * std::abs(alpha);
      note_slip(from, to, std::abs(d));
    }
    Cov2 Sigma_u = Cov2::Zero();
    Sigma_u(0, 0) = var_d;
    Sigma_u(1, 1) = var_alpha;
    filter_.predict(Vec2(d_used, alpha), Sigma_u);
    odometry_ = tracking::predict(odometry_, Vec2(d_used, alpha), Sigma_u);
  }

  void advance_pose(const Increment& inc, double f, double from, double to) {
    const MotionNoise& n = config_.motion;
    Pose2 motion = f >= 1.0 ? inc.motion : Pose2::exp(f * inc.motion.log());
    dead_reckoning_ = dead_reckoning_ * motion;
    const double dist = motion.translation().norm();
    if (use_imu_) motion = Pose2(motion.translation(), imu_turn(from, to));
    Cov3 cov = Cov3::Zero();
    cov(0, 0) = n.sigma_d_m_per_sqrt_m * n.sigma_d_m_per_sqrt_m * dist + n.min_sigma_d_m * n.min_sigma_d_m;
    cov(1, 1) = n.sigma_lateral_m_per_sqrt_m * n.sigma_lateral_m_per_sqrt_m * dist +
                n.min_sigma_d_m * n.min_sigma_d_m;
    cov(2, 2) = n.min_sigma_alpha_rad * n.min_sigma_alpha_rad +
                (use_imu_ ? n.sigma_imu_rad_per_sqrt_s * n.sigma_imu_rad_per_sqrt_s * std::max(0.0, to - from)
                          : n.sigma_alpha_rad_per_sqrt_m * n.sigma_alpha_rad_per_sqrt_m * dist +
                                n.sigma_alpha_rad_per_sqrt_rad * n.sigma_alpha_rad_per_sqrt_rad *
                                    std::abs(motion.yaw()));
    filter_.predict(motion, cov);
    odometry_ = tracking::predict(odometry_, motion, cov);
  }

  void note_slip(double from, double to, double wheel_distance) {
    if (!result_.slips.empty() && result_.slips.back().t_end_s >= from - 1e-9) {
      result_.slips.back().t_end_s = to;
      result_.slips.back().wheel_distance_m += wheel_distance;
    } else {
      result_.slips.push_back({from, to, wheel_distance});
    }
  }

  void insert_keyframe(const ScanPoints& points, ScanLogEntry& entry) {
    if (use_imu_ && config_.imu_absolute_sigma_rad > 0.0) {
      // IMU yaw in the world frame: aligned with the start pose at the first reading (the
      // same as it is when the heading is the IMU's, heading_from_imu).
      const double yaw = imu_.at(entry.t_s) + start_.yaw() - run_.imu.front().yaw_rad;
      filter_.fuse_yaw_relative_to_anchor(
          yaw, config_.imu_absolute_sigma_rad * config_.imu_absolute_sigma_rad);
    }
    matcher_.insert(points.points, filter_.estimate().pose);
    filter_.rebase();
    restart_odometry(entry.t_s);
    entry.keyframe = true;
  }

  // The filter was rebased: the pure odometry since the anchor starts again from zero.
  void restart_odometry(double t) {
    odometry_ = {};
    anchor_t_ = t;
  }

  // The odometry since the anchor as the prior of a match: with the IMU, its yaw also carries
  // the white noise of the two readings it is the difference of.
  PoseWithCovariance odometry_prior() const {
    PoseWithCovariance prior = odometry_;
    if (use_imu_) prior.cov(2, 2) += 2.0 * config_.motion.imu_yaw_white_rad * config_.motion.imu_yaw_white_rad;
    return prior;
  }

  // One scan against the local map: skipped, starts the map, rejected, gated or matched and
  // fused (Eq. 3-4), and then perhaps a keyframe.
  void match_scan(const LaserScan& scan, ScanLogEntry& entry) {
    const ScanPoints points = scan_points(scan, run_.info.robot_description.T_robot_laser,
                                          config_.scan_matcher);
    entry.far_fraction = points.far_fraction();
    if (!usable(points, entry)) return;
    if (matcher_.empty()) {
      entry.status = ScanStatus::kMapStarted;
      insert_keyframe(points, entry);
      return;
    }
    const PoseWithCovariance odometry = odometry_prior();
    const std::optional<ScanMatch> match = match_against_map(points, odometry);
    if (!match) {
      entry.status = ScanStatus::kRejected;
      restart_map_if_lost(points, entry);
      return;
    }
    describe_match(*match, odometry, entry);
    const std::optional<PoseWithCovariance> prior = gate(entry);
    if (!prior) {
      entry.status = ScanStatus::kRejected;
      entry.gated = true;
      restart_map_if_lost(points, entry);
      return;
    }
    entry.status = ScanStatus::kMatched;
    fuse_match(*match, *prior, entry);
    if (matcher_.wants_keyframe(filter_.estimate().pose) || odometry_travel_wants_keyframe()) {
      insert_keyframe(points, entry);
    }
  }

  // Kleiner's rule (too many max-range readings) and too few points: odometry only.
  bool usable(const ScanPoints& points, ScanLogEntry& entry) const {
    const ScanMatcherConfig& mc = config_.scan_matcher;
    if (points.far_fraction() > mc.max_far_fraction) {
      entry.status = ScanStatus::kSkippedFar;
      return false;
    }
    if (points.points.size() < mc.min_points) {
      entry.status = ScanStatus::kRejected;
      return false;
    }
    return true;
  }

  // The anchor's rotation as a 3x3 (x, y, yaw) frame change: anchor frame -> world.
  Mat3 anchor_rotation() const {
    Mat3 R = Mat3::Identity();
    R.topLeftCorner<2, 2>() = filter_.anchor().pose.rotation();
    return R;
  }

  // The match of the points that are not near the range limit (all of them if too few are),
  // searched in a window sized by the odometry since the keyframe (rotated into the world
  // frame, where the correlative window is axis-aligned).
  std::optional<ScanMatch> match_against_map(const ScanPoints& points, const PoseWithCovariance& odometry) {
    const Mat3 R = anchor_rotation();
    const Cov3 window = R * odometry.cov * R.transpose();
    const ScanMatcherConfig& mc = config_.scan_matcher;
    std::vector<Vec2> near = points.points_within(points.range_limit_m - mc.match_range_margin_m,
                                                  run_.info.robot_description.T_robot_laser);
    if (near.size() < mc.min_points) near = points.points;
    return matcher_.match(near, filter_.estimate().pose, &window);
  }

  // Both relative to the keyframe: the match (anchor taken as exact, the map is built around
  // it) and the pure odometry since it, and the squared Mahalanobis distance between them.
  void describe_match(const ScanMatch& match, const PoseWithCovariance& odometry, ScanLogEntry& entry) const {
    const Mat3 R = anchor_rotation();
    entry.keyframe_t_s = anchor_t_;
    entry.match_relative = {filter_.anchor().pose.between(match.pose.pose), R.transpose() * match.pose.cov * R};
    symmetrize(entry.match_relative.cov);
    entry.odometry_relative = odometry;
    entry.innovation_nis = nis(entry.match_relative, odometry);
    entry.score = match.score;
  }

  // The odometry the match is fused with when the gate accepts it (nullopt: gated).
  std::optional<PoseWithCovariance> gate(const ScanLogEntry& entry) const {
    const double g = config_.match_gate_chi2;
    if (g > 0.0 && !(entry.innovation_nis <= g)) return std::nullopt;
    return entry.odometry_relative;
  }

  static double nis(const PoseWithCovariance& a, const PoseWithCovariance& b) {
    Vec3 innovation = a.pose.vector() - b.pose.vector();
    innovation.z() = wrap_angle(innovation.z());
    const Eigen::LDLT<Mat3> S(a.cov + b.cov);
    return innovation.dot(S.solve(innovation));
  }

  // Eq. 3-4 between the odometry since the keyframe and this scan's match. Each match is fused
  // with the odometry alone, not with the estimate that earlier matches against the same map
  // already corrected: their errors are those of one map, not independent.
  void fuse_match(const ScanMatch& match, const PoseWithCovariance& odometry, const ScanLogEntry& entry) {
    if (config_.fuse_match_with_odometry) {
      filter_.set_delta(fuse(odometry, entry.match_relative));
    } else {
      filter_.fuse_relative_to_anchor(match.pose);
    }
  }

  // A keyframe also when the odometry alone has moved a keyframe distance: a match that lags
  // behind the robot (a map that ends where the robot drives on) cannot stop the map growing.
  bool odometry_travel_wants_keyframe() const {
    if (!config_.keyframe_on_odometry_travel) return false;
    const ScanMatcherConfig& c = config_.scan_matcher;
    return odometry_.pose.translation().norm() >= c.keyframe_distance_m ||
           std::abs(odometry_.pose.yaw()) >= c.keyframe_angle_rad;
  }

  // After travelling far beyond the search window without a match, the local map no longer
  // overlaps the scans at the predicted pose: start a new one here.
  void restart_map_if_lost(const ScanPoints& points, ScanLogEntry& entry) {
    const Pose2 pose = filter_.estimate().pose;
    const double gap = (pose.translation() - matcher_.last_keyframe_pose().translation()).norm();
    if (gap < 4.0 * config_.scan_matcher.keyframe_distance_m + config_.scan_matcher.search_linear_m) return;
    matcher_.clear();
    entry.status = ScanStatus::kMapStarted;
    insert_keyframe(points, entry);
  }

  const Run& run_;
  const TrackerConfig& config_;
  ScanMatcher matcher_;
  Pose2 start_;
  PoseFilter filter_;
  detail::ImuYaw imu_;
  bool use_imu_ = false;
  Pose2 dead_reckoning_;
  PoseWithCovariance odometry_;  // pure odometry since the filter's anchor, in its frame
  double anchor_t_ = 0.0;        // time of the anchor (keyframe or tag passage)
  TrackResult result_;
};

void check_positive(double v, const char* name) {
  if (!(v >= 0.0) || !std::isfinite(v)) throw ConfigError(std::string(name) + " must be finite and >= 0");
}

}  // namespace

void MotionNoise::validate() const {
  check_positive(sigma_d_m_per_sqrt_m, "MotionNoise.sigma_d_m_per_sqrt_m");
  check_positive(sigma_lateral_m_per_sqrt_m, "MotionNoise.sigma_lateral_m_per_sqrt_m");
  check_positive(sigma_alpha_rad_per_sqrt_m, "MotionNoise.sigma_alpha_rad_per_sqrt_m");
  check_positive(sigma_alpha_rad_per_sqrt_rad, "MotionNoise.sigma_alpha_rad_per_sqrt_rad");
  check_positive(sigma_imu_rad_per_sqrt_s, "MotionNoise.sigma_imu_rad_per_sqrt_s");
  check_positive(slip_sigma_m_per_sqrt_m, "MotionNoise.slip_sigma_m_per_sqrt_m");
  check_positive(imu_yaw_white_rad, "MotionNoise.imu_yaw_white_rad");
  if (!(min_sigma_d_m > 0.0)) throw ConfigError("MotionNoise.min_sigma_d_m must be > 0");
  if (!(min_sigma_alpha_rad > 0.0)) throw ConfigError("MotionNoise.min_sigma_alpha_rad must be > 0");
}

void TrackerConfig::validate() const {
  motion.validate();
  scan_matcher.validate();
  if (!(track_width_scale > 0.0) || !std::isfinite(track_width_scale)) {
    throw ConfigError("TrackerConfig.track_width_scale must be positive");
  }
  check_positive(tag_passage_gap_s, "TrackerConfig.tag_passage_gap_s");
  check_positive(imu_absolute_sigma_rad, "TrackerConfig.imu_absolute_sigma_rad");
  check_positive(match_gate_chi2, "TrackerConfig.match_gate_chi2");
  if (!initial_cov.allFinite() || !initial_cov.isApprox(initial_cov.transpose()) ||
      initial_cov.diagonal().minCoeff() < 0.0) {
    throw ConfigError("TrackerConfig.initial_cov must be a finite symmetric covariance");
  }
}

const char* to_string(ScanStatus status) {
  switch (status) {
    case ScanStatus::kMatched: return "matched";
    case ScanStatus::kMapStarted: return "map_started";
    case ScanStatus::kSkippedFar: return "skipped_far";
    case ScanStatus::kRejected: return "rejected";
    case ScanStatus::kDisabled: return "disabled";
  }
  return "unknown";
}

std::size_t TrackResult::count(ScanStatus status) const {
  return static_cast<std::size_t>(std::count_if(
      scans.begin(), scans.end(), [&](const ScanLogEntry& e) { return e.status == status; }));
}

std::vector<TagReadGroup> group_tag_reads(const std::vector<HfTagRead>& reads, double gap_s) {
  std::vector<TagReadGroup> groups;
  for (const HfTagRead& r : reads) {
    if (!groups.empty() && groups.back().tag == r.tag && r.t_s - groups.back().t_last_s <= gap_s) {
      groups.back().t_last_s = r.t_s;
      ++groups.back().reads;
    } else {
      groups.push_back({r.tag, r.t_s, r.t_s, 1});
    }
  }
  return groups;
}

TrackResult track(const Run& run, const TrackerConfig& config, const SlipModel* slip_model) {
  config.validate();
  require_sorted(run.imu, "imu");
  require_sorted(run.scans, "scans");
  require_sorted(run.hf_reads, "hf_reads");
  require_sorted(run.odometry, "odometry");
  std::vector<Increment> increments;
  std::string source;
  if (run.wheel_ticks.size() >= 2) {
    increments = wheel_increments(run, config, slip_model);
    source = "wheel_ticks";
  } else if (run.odometry.size() >= 2) {
    increments = pose_increments(run.odometry);
    source = "odometry_poses";
  } else {
    throw std::invalid_argument("track: the run has neither wheel ticks nor odometry poses");
  }
  const std::vector<TagReadGroup> tags = group_tag_reads(run.hf_reads, config.tag_passage_gap_s);
  Tracker tracker(run, config);
  std::size_t next_scan = 0;
  std::size_t next_tag = 0;
  const auto next_event_time = [&] {
    const double ts = next_scan < run.scans.size() ? run.scans[next_scan].t_s : kInf;
    const double tt = next_tag < tags.size() ? tags[next_tag].t_mid_s() : kInf;
    return std::min(ts, tt);
  };
  const auto handle_next_event = [&] {
    const double ts = next_scan < run.scans.size() ? run.scans[next_scan].t_s : kInf;
    const double tt = next_tag < tags.size() ? tags[next_tag].t_mid_s() : kInf;
    if (tt <= ts) {
      tracker.on_tag(tags[next_tag++]);
    } else {
      tracker.on_scan(run.scans[next_scan++]);
    }
  };
  const bool record_steps = run.scans.empty();
  for (const Increment& inc : increments) {
    double from = inc.t0;
    while (next_event_time() <= inc.t1) {
      const double te = std::max(next_event_time(), from);
      if (te > from) {
        tracker.advance(inc, from, te);
        from = te;
      }
      handle_next_event();
    }
    if (inc.t1 > from || inc.t1 <= inc.t0) tracker.advance(inc, from, std::max(from, inc.t1));
    if (record_steps) tracker.record(inc.t1);
  }
  while (next_event_time() < kInf) handle_next_event();
  return tracker.finish(source);
}

std::vector<TagPassage> track_tag_passages(const Run& run, const TrackerConfig& config,
                                           const SlipModel* slip_model) {
  return track(run, config, slip_model).tag_passages;
}

}  // namespace rfidslam::tracking
