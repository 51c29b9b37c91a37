#include "rfidslam/core/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rfidslam {

Trajectory to_trajectory(const std::vector<TruthState>& truth) {
  Trajectory out;
  out.reserve(truth.size());
  for (const TruthState& s : truth) out.push_back({s.t_s, s.pose});
  return out;
}

void require_sorted(const Trajectory& trajectory, const char* what) {
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    if (!std::isfinite(trajectory[i].t_s)) {
      throw std::invalid_argument(std::string(what) + ": time " + std::to_string(i) +
                                  " is not finite");
    }
    if (i > 0 && trajectory[i].t_s < trajectory[i - 1].t_s) {
      throw std::invalid_argument(std::string(what) + ": times decrease at sample " +
                                  std::to_string(i));
    }
  }
}

std::optional<Pose2> interpolate(const Trajectory& trajectory, double t_s, double max_gap_s) {
  if (trajectory.empty() || !(t_s >= trajectory.front().t_s) || t_s > trajectory.back().t_s) {
    return std::nullopt;
  }
  // First sample at or after t_s; exists because t_s <= back().t_s.
  const auto after = std::lower_bound(trajectory.begin(), trajectory.end(), t_s,
                                      [](const StampedPose& s, double t) { return s.t_s < t; });
  if (after->t_s == t_s) return after->pose;
  const StampedPose& b = *after;
  const StampedPose& a = *(after - 1);
  if (b.t_s - a.t_s > max_gap_s) return std::nullopt;
  const double s = (t_s - a.t_s) / (b.t_s - a.t_s);
  const Vec2 p = a.pose.translation() + s * (b.pose.translation() - a.pose.translation());
  const double yaw = a.pose.yaw() + s * wrap_angle(b.pose.yaw() - a.pose.yaw());
  return Pose2(p, yaw);
}

}  // namespace rfidslam
