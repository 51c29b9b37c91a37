#include "rfidslam/tags/correction.hpp"

#include <algorithm>

namespace rfidslam::tags {
namespace {

// The pose X(t) moved rigidly with a passage: X' X^-1 X(t).
Pose2 moved_with(const PoseCorrection& c, const Pose2& pose) {
  return c.corrected * c.tracked.between(pose);
}

// Distance travelled along the tracked trajectory up to each sample.
std::vector<double> travelled(const std::vector<StampedPose>& tracked) {
  std::vector<double> d(tracked.size(), 0.0);
  for (std::size_t i = 1; i < tracked.size(); ++i) {
    d[i] = d[i - 1] + (tracked[i].pose.translation() - tracked[i - 1].pose.translation()).norm();
  }
  return d;
}

// Travelled distance at time t, by linear interpolation between samples.
double travelled_at(const std::vector<StampedPose>& tracked,
                    const std::vector<double>& d,
                    double t) {
  const auto it = std::lower_bound(tracked.begin(), tracked.end(), t,
                                   [](const StampedPose& p, double time) { return p.t_s < time; });
  if (it == tracked.begin()) return d.front();
  if (it == tracked.end()) return d.back();
  const auto i = static_cast<std::size_t>(it - tracked.begin());
  const double span = tracked[i].t_s - tracked[i - 1].t_s;
  const double s = span > 0.0 ? (t - tracked[i - 1].t_s) / span : 1.0;
  return d[i - 1] + s * (d[i] - d[i - 1]);
}

// Share of the way from a to b at distance x; by time when the robot did not move.
double share(double x, double t, double x_a, double x_b, double t_a, double t_b) {
  if (x_b - x_a > 1e-9) return std::clamp((x - x_a) / (x_b - x_a), 0.0, 1.0);
  if (t_b - t_a > 1e-12) return std::clamp((t - t_a) / (t_b - t_a), 0.0, 1.0);
  return 1.0;
}

}  // namespace

std::vector<StampedPose> correct_trajectory(const std::vector<StampedPose>& tracked,
                                            const std::vector<PoseCorrection>& corrections) {
  if (corrections.empty() || tracked.empty()) return tracked;
  const std::vector<double> d = travelled(tracked);
  std::vector<double> d_corr;
  for (const PoseCorrection& c : corrections) d_corr.push_back(travelled_at(tracked, d, c.t_s));

  std::vector<StampedPose> out;
  out.reserve(tracked.size());
  std::size_t b = 0;  // first correction at or after the sample's time
  for (std::size_t i = 0; i < tracked.size(); ++i) {
    const double t = tracked[i].t_s;
    while (b < corrections.size() && corrections[b].t_s < t) ++b;
    const Pose2& X = tracked[i].pose;
    if (b == 0) {
      out.push_back({t, moved_with(corrections.front(), X)});
    } else if (b == corrections.size()) {
      out.push_back({t, moved_with(corrections.back(), X)});
    } else {
      const PoseCorrection& ca = corrections[b - 1];
      const PoseCorrection& cb = corrections[b];
      const Pose2 from_a = moved_with(ca, X);
      const Pose2 from_b = moved_with(cb, X);
      const double s = share(d[i], t, d_corr[b - 1], d_corr[b], ca.t_s, cb.t_s);
      out.push_back({t, from_a * Pose2::exp(s * from_a.between(from_b).log())});
    }
  }
  return out;
}

}  // namespace rfidslam::tags
