#include "rfidslam/tags/laser_loops.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "rectangle_scenario.hpp"
#include "rfidslam/core/errors.hpp"
#include "rfidslam/core/trajectory.hpp"
#include "rfidslam/tags/tag_slam.hpp"
#include "rfidslam/tags/team.hpp"

namespace rfidslam::tags {
namespace {

// Covariance since the last tag after d metres along x: 1 cm^2 per metre in x and y.
Cov3 since(double d) { return Vec3(1e-4 * d, 1e-4 * d, 1e-8).asDiagonal(); }

TEST(LaserLoops, TheGateIsTheMahalanobisDistanceToTheCorrectedEstimate) {
  const LaserLoopConfig config;  // estimate 0.3 m / 3 deg, gate 16.27
  const Pose2 estimate(1.0, 0.0, 0.0);
  const PoseWithCovariance near{Pose2(1.3, 0.0, 0.0), Vec3(1e-4, 1e-4, 1e-4).asDiagonal()};
  EXPECT_NEAR(loop_gate_chi2(estimate, near, config), 0.09 / (0.09 + 1e-4), 1e-9);
  EXPECT_TRUE(passes_loop_gate(estimate, near, config));
  // A wrong match: the scan fitted onto the neighbouring door of a corridor, 1.5 m on.
  const PoseWithCovariance wrong{Pose2(2.5, 0.0, 0.0), near.cov};
  EXPECT_NEAR(loop_gate_chi2(estimate, wrong, config), 2.25 / (0.09 + 1e-4), 1e-9);
  EXPECT_FALSE(passes_loop_gate(estimate, wrong, config));
  // ... or turned by 15 deg.
  const PoseWithCovariance turned{Pose2(1.0, 0.0, deg_to_rad(15.0)), near.cov};
  EXPECT_FALSE(passes_loop_gate(estimate, turned, config));
}

TEST(LaserLoops, InvalidConfigNamesTheField) {
  LaserLoopConfig config;
  config.revisit_radius_m = 0.0;
  config.min_score = 1.5;
  try {
    config.validate();
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("revisit_radius_m"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("min_score"), std::string::npos) << e.what();
  }
  TagSlamConfig slam;
  slam.laser_loops.gate_chi2 = -1.0;
  EXPECT_THROW(slam.validate(), ConfigError);
}

// Out 10 m along x past tag 1 to tag 2 and back the same way; the tracker over-reports the
// way back by 10 % (slip). Keyframes at 5 m on the way out and on the way back, where the robot
// really was at the same place: tracked 0.5 m apart.
struct OutAndBack {
  std::vector<TagPassages> sequences;
  SequenceLoops loops;
};

OutAndBack out_and_back() {
  OutAndBack c;
  c.sequences.push_back({make_passage(1, 0.0, Pose2(0.0, 0.0, 0.0), Cov3::Zero()),
                         make_passage(2, 10.0, Pose2(10.0, 0.0, 0.0), since(10.0))});
  c.loops.keyframes = {{5.0, Pose2(5.0, 0.0, 0.0), since(5.0)},
                       {15.0, Pose2(4.5, 0.0, kPi), since(5.5)}};
  return c;
}

TEST(LaserLoops, KeyframesWithoutLoopsLeaveThePassagesWhereTheyWere) {
  const OutAndBack c = out_and_back();
  TagSlamConfig config;
  config.variant = Variant::kNonlinear;
  TagGraph plain = build_nonlinear_tag_graph(c.sequences, config.graph);
  TagGraph split = build_nonlinear_tag_graph(c.sequences, {c.loops}, config.graph);
  ASSERT_EQ(split.keyframe_vertex.at(0).size(), 2u);
  EXPECT_EQ(split.graph.poses().size(), plain.graph.poses().size() + 2);
  // out: P1 - K0 - P2 (two edges instead of one), back: P2 - K1.
  EXPECT_EQ(split.graph.pose_edges().size(), plain.graph.pose_edges().size() + 2);
  ASSERT_TRUE(solve_tag_graph(plain, config).solved);
  ASSERT_TRUE(solve_tag_graph(split, config).solved);
  for (std::size_t k = 0; k < 2; ++k) {
    const Pose2& a = plain.graph.pose(plain.passage_vertex[k]).pose;
    const Pose2& b = split.graph.pose(split.passage_vertex[k]).pose;
    EXPECT_NEAR((a.translation() - b.translation()).norm(), 0.0, 1e-6);
  }
  // Without loops the keyframes stay on the tracked chain.
  EXPECT_NEAR(split.graph.pose(split.keyframe_vertex[0][1]).pose.x(), 4.5, 1e-6);
}

TEST(LaserLoops, ALoopEdgeMovesTheRevisitOntoTheMatch) {
  OutAndBack c = out_and_back();
  // The match: the second keyframe at the first's place, turned round.
  c.loops.loops.push_back(
      {0, 1, {Pose2(0.0, 0.0, kPi), Vec3(1e-6, 1e-6, 1e-6).asDiagonal()}, 0.9, 1.0});
  TagSlamConfig config;
  config.variant = Variant::kNonlinear;
  TagGraph g = build_nonlinear_tag_graph(c.sequences, {c.loops}, config.graph);
  ASSERT_EQ(g.laser_loop_edges.at(0).size(), 1u);
  EXPECT_EQ(g.graph.pose_edges()[g.laser_loop_edges[0][0]].from, g.keyframe_vertex[0][0]);
  EXPECT_EQ(g.graph.pose_edges()[g.laser_loop_edges[0][0]].to, g.keyframe_vertex[0][1]);
  ASSERT_TRUE(solve_tag_graph(g, config).solved);
  const Pose2& k0 = g.graph.pose(g.keyframe_vertex[0][0]).pose;
  const Pose2& k1 = g.graph.pose(g.keyframe_vertex[0][1]).pose;
  EXPECT_LT((k1.translation() - k0.translation()).norm(), 0.01);
  // The loop K0 - P2 - K1 - K0 leaves out P1 - K0: keyframe 0 stays, and the 0.5 m are shared
  // by the chain's two edges in proportion to their covariance (5 and 5.5 m, plus the floors):
  // tag 2's passage moves by about half of it.
  EXPECT_NEAR(k0.x(), 5.0, 1e-3);
  const Pose2& p2 = g.graph.pose(g.passage_vertex[1]).pose;
  EXPECT_NEAR(p2.x() - 10.0, 0.5 * (5e-4 + 2.5e-5) / (10.5e-4 + 5e-5), 0.01);
}

// A room of 8 x 4 m with a pillar, seen by a 240 deg laser (1 deg, 4 m) from a robot driving
// 1.5 laps around the pillar. The tracker drifts 1 cm per metre travelled towards +x (slip it
// missed), heading right; its covariance grows by 1 cm^2 per metre since the last tag. Tags at
// the start corner (passed at the start and after the first lap) and at the opposite corner.
struct Room {
  std::vector<std::pair<Vec2, Vec2>> walls;
  std::vector<StampedPose> truth;
  std::vector<LaserScan> scans;
  LaserLog laser;
  TagPassages passages;
};

double cast(const std::vector<std::pair<Vec2, Vec2>>& walls, const Vec2& o, const Vec2& d) {
  double best = 4.0;
  for (const auto& [a, b] : walls) {
    const Vec2 e = b - a;
    const double den = d.x() * e.y() - d.y() * e.x();
    if (std::abs(den) < 1e-12) continue;
    const Vec2 w = a - o;
    const double t = (w.x() * e.y() - w.y() * e.x()) / den;
    const double u = (w.x() * d.y() - w.y() * d.x()) / den;
    if (t > 0.0 && u >= 0.0 && u <= 1.0) best = std::min(best, t);
  }
  return best;
}

Room room() {
  Room r;
  const auto box = [&](double x0, double y0, double x1, double y1) {
    r.walls.push_back({{x0, y0}, {x1, y0}});
    r.walls.push_back({{x1, y0}, {x1, y1}});
    r.walls.push_back({{x1, y1}, {x0, y1}});
    r.walls.push_back({{x0, y1}, {x0, y0}});
  };
  box(0.0, 0.0, 8.0, 4.0);
  box(3.0, 1.6, 3.6, 2.4);  // the pillar
  box(6.0, 1.8, 6.3, 2.1);  // a post, so that the laps' halves differ
  const std::vector<Vec2> corners{{1, 1}, {7, 1}, {7, 3}, {1, 3}};
  std::vector<Vec2> path;
  for (int leg = 0; leg < 6; ++leg) {
    const Vec2 a = corners[leg % 4];
    const Vec2 b = corners[(leg + 1) % 4];
    const int n = static_cast<int>(std::round((b - a).norm() / 0.1));
    for (int i = 0; i < n; ++i) path.push_back(a + (b - a) * (double(i) / n));
  }
  // Passages: tag 1 at the start and after the first lap (path index 160), tag 2 at (7, 3).
  const std::vector<std::pair<std::size_t, std::uint64_t>> tags{{0, 1}, {80, 2}, {160, 1}};
  double travel = 0.0;
  double since_tag = 0.0;
  std::size_t next_tag = 0;
  for (std::size_t k = 0; k < path.size(); ++k) {
    const Vec2 next = k + 1 < path.size() ? path[k + 1] : path[k] + (path[k] - path[k - 1]);
    const double yaw = std::atan2(next.y() - path[k].y(), next.x() - path[k].x());
    const double t = 0.2 * static_cast<double>(k);
    const Pose2 truth(path[k].x(), path[k].y(), yaw);
    r.truth.push_back({t, truth});
    LaserScan scan{t, deg_to_rad(-120.0), deg_to_rad(1.0), 4.0, {}};
    for (int b = 0; b <= 240; ++b) {
      const double angle = yaw + scan.angle_min_rad + b * scan.angle_increment_rad;
      scan.ranges_m.push_back(
          static_cast<float>(cast(r.walls, path[k], Vec2(std::cos(angle), std::sin(angle)))));
    }
    r.scans.push_back(scan);
    if (k > 0) {
      travel += (path[k] - path[k - 1]).norm();
      since_tag += (path[k] - path[k - 1]).norm();
    }
    tracking::TrackedPose p;
    p.t_s = t;
    p.estimate.pose = Pose2(path[k].x() + 0.01 * travel, path[k].y(), yaw);
    p.cov_since_tag = Vec3(1e-4 * since_tag, 1e-4 * since_tag, 1e-6 * since_tag).asDiagonal();
    if (next_tag < tags.size() && tags[next_tag].first == k) {
      r.passages.push_back(make_passage(tags[next_tag].second, t, p.estimate.pose,
                                        p.cov_since_tag));
      ++next_tag;
      since_tag = 0.0;
      p.cov_since_tag = Cov3::Zero();
    }
    r.laser.poses.push_back(p);
  }
  r.laser.scans = r.scans;
  return r;
}

TEST(LaserLoops, RevisitsOfTheCorrectedTrajectoryAreMatchedAtTheTruth) {
  const Room r = room();
  const LaserLoopResult found = find_laser_loops(r.laser, r.passages, r.truth, LaserLoopConfig{});
  // The second lap revisits the first: a node per metre from 5 m on (~10 m of the 24 m).
  EXPECT_GE(found.loops.size(), 6u) << "candidates " << found.candidates << " low score "
                                    << found.low_score << " gated " << found.gated;
  EXPECT_EQ(found.gated, 0u);
  for (std::size_t k = 1; k < found.keyframes.size(); ++k) {
    EXPECT_LT(found.keyframes[k - 1].t_s, found.keyframes[k].t_s);
  }
  for (const LaserLoop& loop : found.loops) {
    const Pose2 a = *interpolate(r.truth, found.keyframes.at(loop.from).t_s);
    const Pose2 b = *interpolate(r.truth, found.keyframes.at(loop.to).t_s);
    EXPECT_LT((a.between(b).translation() - loop.relative.pose.translation()).norm(), 0.05);
    EXPECT_GE(loop.score, LaserLoopConfig{}.min_score);
  }
}

TEST(LaserLoops, AMatchFarFromTheCorrectedEstimateIsRejectedByTheGate) {
  const Room r = room();
  // The corrected trajectory is wrong by 1.5 m along the room on the second lap, and the
  // window is wide enough for the matcher to find the true place: each match then lies 1.5 m
  // from the estimate (chi^2 25 against the gate's 16.27).
  std::vector<StampedPose> corrected = r.truth;
  for (std::size_t k = corrected.size() / 2; k < corrected.size(); ++k) {
    const Pose2& p = corrected[k].pose;
    corrected[k].pose = Pose2(p.x() + 1.5, p.y(), p.yaw());
  }
  LaserLoopConfig config;
  config.matcher.search_linear_m = 2.0;
  const LaserLoopResult found = find_laser_loops(r.laser, r.passages, corrected, config);
  EXPECT_GE(found.gated, 5u) << "candidates " << found.candidates << " low score "
                             << found.low_score;
  EXPECT_LE(found.loops.size(), found.candidates / 4);
  // With a laser log whose poses and scans differ in number: a clear error.
  LaserLog broken = r.laser;
  broken.poses.pop_back();
  EXPECT_THROW(find_laser_loops(broken, r.passages, corrected, config), std::invalid_argument);
}

TEST(LaserLoops, TheTeamSolveClosesThemAndLowersTheErrorOfTheGraph) {
  const Room r = room();
  std::vector<StampedPose> tracked;
  for (const tracking::TrackedPose& p : r.laser.poses) tracked.push_back({p.t_s, p.estimate.pose});
  RobotLog robot{"room", tracked, r.passages, r.laser};
  // The loops go into the non-linear graph: compared with it (the linear variant takes the
  // robot to be exactly at a tag's estimate at every passage, so this drift, linear in the
  // travel up to the last tag, costs it nothing before the second lap).
  TagSlamConfig config;
  config.variant = Variant::kNonlinear;
  const TeamSlamResult off = run_team_tag_slam({robot}, config);
  config.laser_loops.enabled = true;
  const TeamSlamResult on = run_team_tag_slam({robot}, config);
  const auto error = [&](const std::vector<StampedPose>& estimate) {
    double sum = 0.0;
    for (std::size_t k = 0; k < estimate.size(); ++k) {
      sum += (estimate[k].pose.translation() - r.truth[k].pose.translation()).norm();
    }
    return sum / static_cast<double>(estimate.size());
  };
  ASSERT_EQ(on.group_laser_loops.size(), 1u);
  EXPECT_EQ(off.group_laser_loops.at(0).accepted, 0u);
  EXPECT_GE(on.group_laser_loops[0].accepted, 5u);
  EXPECT_EQ(on.group_graphs.at(0).laser_loop_edges.at(0).size(), on.group_laser_loops[0].accepted);
  const double off_m = error(off.corrected.at(0));  // 0.068 m (tracked: 0.120 m)
  const double on_m = error(on.corrected.at(0));    // 0.028 m
  EXPECT_LT(on_m, 0.5 * off_m) << "off " << off_m << " on " << on_m;
  // The last metres, after the last tag: the tag graph carries the drift on, the loops of the
  // second lap onto the first take most of it out.
  const std::size_t last = r.truth.size() - 1;
  const auto at_end = [&](const TeamSlamResult& t) {
    return (t.corrected[0][last].pose.translation() - r.truth[last].pose.translation()).norm();
  };
  EXPECT_LT(at_end(on), 0.6 * at_end(off)) << "off " << at_end(off) << " on " << at_end(on);
}

}  // namespace
}  // namespace rfidslam::tags
