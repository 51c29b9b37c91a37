// Test scenario of the tags tests: a robot driving laps around a rectangle over tags.
#pragma once

#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "rfidslam/tags/tag_slam.hpp"

namespace rfidslam::tags {

/// A passage of `tag` at time t with the tracked pose and the covariance since the previous.
inline TagPassage make_passage(std::uint64_t tag, double t, const Pose2& pose, const Cov3& since) {
  TagPassage p;
  p.tag = TagId{tag};
  p.t_s = t;
  p.reads = 1;
  p.pose = {pose, Cov3::Zero()};
  p.displacement_cov = since;
  return p;
}

// A robot driving `laps` times around a w x h rectangle in 0.1 m steps, with tags at the
// corners and edge midpoints. Odometry distance has noise and, on the first side (loose
// ground: the wheels spin), over-reports by `slip_error`; the heading may drift by
// `yaw_error_per_m`. Passages carry the covariance accumulated since the previous tag from
// the per-step distance and yaw noise (yaw_sigma_per_step).
struct Scenario {
  std::vector<StampedPose> truth;
  std::vector<StampedPose> tracked;
  TagPassages passages;
  std::map<std::uint64_t, Vec2> tag_truth;
};

inline Scenario drive_rectangle(double w,
                                double h,
                                int laps,
                                double slip_error,
                                double sigma_per_m,
                                std::uint64_t seed,
                                double yaw_error_per_m = 0.0,
                                double yaw_sigma_per_step = 1e-3,
                                double slip_sigma_per_m = 0.0,
                                double yaw_noise_per_step = 0.0) {
  const std::vector<Vec2> corners{{0, 0}, {w, 0}, {w, h}, {0, h}};
  std::vector<Vec2> tags;
  for (int i = 0; i < 4; ++i) {
    tags.push_back(corners[i]);
    tags.push_back(0.5 * (corners[i] + corners[(i + 1) % 4]));
  }
  Scenario s;
  for (std::size_t i = 0; i < tags.size(); ++i) s.tag_truth[i + 1] = tags[i];
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double step = 0.1;
  Vec2 est = Vec2::Zero();
  double est_yaw_error = 0.0;
  Cov3 since = Cov3::Zero();
  double t = 0.0;
  for (int lap = 0; lap < laps; ++lap) {
    for (int side = 0; side < 4; ++side) {
      const Vec2 a = corners[side];
      const Vec2 b = corners[(side + 1) % 4];
      const double yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
      const int n = static_cast<int>(std::lround((b - a).norm() / step));
      for (int k = 0; k < n; ++k) {
        const Vec2 p = a + (b - a) * (static_cast<double>(k) / n);
        for (std::size_t i = 0; i < tags.size(); ++i) {
          if ((tags[i] - p).norm() < 1e-9) {
            const Pose2 tracked_pose(est, yaw + est_yaw_error);
            s.passages.push_back(make_passage(i + 1, t, tracked_pose, since));
            since = Cov3::Zero();
          }
        }
        s.truth.push_back({t, Pose2(p, yaw)});
        s.tracked.push_back({t, Pose2(est, yaw + est_yaw_error)});
        const double scale = side == 0 ? 1.0 + slip_error : 1.0;
        const double d = step * scale + sigma_per_m * std::sqrt(step) * normal(rng);
        const double heading = yaw + est_yaw_error;
        est += d * Vec2(std::cos(heading), std::sin(heading));
        est_yaw_error += yaw_error_per_m * step + yaw_noise_per_step * normal(rng);
        const Vec2 dir(std::cos(heading), std::sin(heading));
        // A slip detector flags the loose ground and inflates the distance covariance there.
        const double sigma = side == 0 ? sigma_per_m + slip_sigma_per_m : sigma_per_m;
        since.topLeftCorner<2, 2>() +=
            sigma * sigma * step * dir * dir.transpose() + 1e-6 * Mat2::Identity();
        since(2, 2) += yaw_sigma_per_step * yaw_sigma_per_step;
        t += 0.1;
      }
    }
  }
  return s;
}

inline double mean_tag_error(const std::vector<TagEstimate>& tags, const Scenario& s) {
  // Both frames start at the first tag (the gauge), which is at the origin in truth.
  double sum = 0.0;
  for (const TagEstimate& e : tags) sum += (e.position - s.tag_truth.at(e.tag.value)).norm();
  return sum / static_cast<double>(tags.size());
}

inline double mean_position_error(const std::vector<StampedPose>& est, const Scenario& s) {
  double sum = 0.0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    sum += (est[i].pose.translation() - s.truth[i].pose.translation()).norm();
  }
  return sum / static_cast<double>(est.size());
}

}  // namespace rfidslam::tags
