#include "rfidslam/tags/team.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <queue>
#include <set>
#include <utility>

namespace rfidslam::tags {
namespace {

using TagPositions = std::map<std::uint64_t, Vec2>;

// Each tag's antenna position at its first passage, in the robot's own frame.
TagPositions first_positions(const RobotLog& robot, const TagGraphConfig& config) {
  TagPositions out;
  for (const TagPassage& p : robot.passages) {
    out.emplace(p.tag.value, p.pose.pose.act(config.antenna_offset_m));
  }
  return out;
}

// Mean of (position in a) - (position in b) over shared tags; nullopt when none is shared.
std::optional<Vec2> shared_offset(const TagPositions& a, const TagPositions& b) {
  Vec2 sum = Vec2::Zero();
  int n = 0;
  for (const auto& [tag, pa] : a) {
    const auto it = b.find(tag);
    if (it == b.end()) continue;
    sum += pa - it->second;
    ++n;
  }
  if (n == 0) return std::nullopt;
  return sum / n;
}

// Groups of robots connected by shared tags, with each robot's offset into its group's frame
// (breadth-first from the group's first robot; positions are compared in the group frame).
void group_robots(const std::vector<TagPositions>& tags, TeamSlamResult& out) {
  const std::size_t n = tags.size();
  out.group_of_robot.assign(n, n);
  out.initial_offset.assign(n, Vec2::Zero());
  for (std::size_t first = 0; first < n; ++first) {
    if (out.group_of_robot[first] != n) continue;
    const std::size_t group = out.groups.size();
    out.groups.push_back({first});
    out.group_of_robot[first] = group;
    std::queue<std::size_t> todo;
    todo.push(first);
    while (!todo.empty()) {
      const std::size_t q = todo.front();
      todo.pop();
      for (std::size_t r = 0; r < n; ++r) {
        if (out.group_of_robot[r] != n) continue;
        const std::optional<Vec2> offset = shared_offset(tags[q], tags[r]);
        if (!offset) continue;
        out.group_of_robot[r] = group;
        out.initial_offset[r] = out.initial_offset[q] + *offset;
        out.groups[group].push_back(r);
        todo.push(r);
      }
    }
  }
}

std::vector<StampedPose> shifted(const std::vector<StampedPose>& poses, const Vec2& offset) {
  std::vector<StampedPose> out = poses;
  for (StampedPose& p : out) p.pose = Pose2(p.pose.translation() + offset, p.pose.yaw());
  return out;
}

TagPassages shifted(const TagPassages& passages, const Vec2& offset) {
  TagPassages out = passages;
  for (TagPassage& p : out) {
    p.pose.pose = Pose2(p.pose.pose.translation() + offset, p.pose.pose.yaw());
  }
  return out;
}

std::string names_of(const std::vector<RobotLog>& robots, const std::vector<std::size_t>& ids) {
  std::string out;
  for (const std::size_t i : ids) out += (out.empty() ? "" : ", ") + robots[i].name;
  return out;
}

// Each member's laser loops on its corrected trajectory, keyframes moved into the group frame.
std::vector<SequenceLoops> laser_loops_of(const std::vector<RobotLog>& robots,
                                          const std::vector<std::size_t>& members,
                                          const std::vector<TagPassages>& sequences,
                                          const TeamSlamResult& out,
                                          const LaserLoopConfig& config,
                                          LaserLoopSummary& summary) {
  std::vector<SequenceLoops> loops(members.size());
  for (std::size_t m = 0; m < members.size(); ++m) {
    const RobotLog& robot = robots[members[m]];
    if (robot.laser.empty()) continue;
    LaserLoopResult r =
        find_laser_loops(robot.laser, sequences[m], out.corrected[members[m]], config);
    const Vec2& offset = out.initial_offset[members[m]];
    for (LoopKeyframe& k : r.keyframes) {
      k.tracked = Pose2(k.tracked.translation() + offset, k.tracked.yaw());
    }
    summary.candidates += r.candidates;
    summary.low_score += r.low_score;
    summary.gated += r.gated;
    loops[m] = {std::move(r.keyframes), std::move(r.loops)};
  }
  return loops;
}

// Squared error of a pose edge at the graph's estimate, e = t2v(Z^-1 X_from^-1 X_to).
double edge_chi2(const graph::PoseGraph& g, const graph::PoseEdge& e) {
  const Pose2 X = g.pose(e.from).pose.between(g.pose(e.to).pose);
  Vec3 err = e.measurement.between(X).vector();
  err.z() = wrap_angle(err.z());
  return err.dot(e.information * err);
}

// Drops the loops whose edge residual exceeds the gate; returns how many.
std::size_t drop_inconsistent_loops(const TagGraph& g,
                                    double gate_chi2,
                                    std::vector<SequenceLoops>& loops) {
  std::size_t dropped = 0;
  for (std::size_t s = 0; s < loops.size(); ++s) {
    std::vector<LaserLoop> kept;
    for (std::size_t l = 0; l < loops[s].loops.size(); ++l) {
      const graph::PoseEdge& e = g.graph.pose_edges()[g.laser_loop_edges[s][l]];
      if (edge_chi2(g.graph, e) <= gate_chi2) {
        kept.push_back(loops[s].loops[l]);
      } else {
        ++dropped;
      }
    }
    loops[s].loops = std::move(kept);
  }
  return dropped;
}

std::size_t loop_count(const std::vector<SequenceLoops>& loops) {
  std::size_t n = 0;
  for (const SequenceLoops& l : loops) n += l.loops.size();
  return n;
}

struct LoopSolve {
  TagGraph graph;
  SolveSummary summary;
};

// The non-linear graph with `loops`, solved; the loops whose residual then exceeds the gate are
// removed from `loops` (counted in `dropped`) and the graph is built and solved once more.
// Nullopt when a solve fails or no loop is left.
std::optional<LoopSolve> solve_with_loops(const std::vector<TagPassages>& sequences,
                                          std::vector<SequenceLoops>& loops,
                                          const TagSlamConfig& nonlinear,
                                          std::size_t& dropped) {
  LoopSolve out{build_nonlinear_tag_graph(sequences, loops, nonlinear.graph), {}};
  out.summary = solve_tag_graph(out.graph, nonlinear);
  if (!out.summary.solved) return std::nullopt;
  dropped = drop_inconsistent_loops(out.graph, nonlinear.laser_loops.gate_chi2, loops);
  if (dropped == 0) return out;
  if (loop_count(loops) == 0) return std::nullopt;
  out.graph = build_nonlinear_tag_graph(sequences, loops, nonlinear.graph);
  out.summary = solve_tag_graph(out.graph, nonlinear);
  if (!out.summary.solved) return std::nullopt;
  return out;
}

// Each member's trajectory corrected at its passages and loop keyframes from the graph `g`.
void correct_with_loops(const TagGraph& g,
                        const std::vector<std::size_t>& members,
                        const std::vector<TagPassages>& sequences,
                        const std::vector<SequenceLoops>& loops,
                        const std::vector<std::vector<StampedPose>>& tracked,
                        const TagSlamConfig& nonlinear,
                        TeamSlamResult& out) {
  std::size_t first_passage = 0;
  for (std::size_t m = 0; m < members.size(); ++m) {
    std::vector<PoseCorrection> c = passage_corrections(g, sequences[m], nonlinear, first_passage);
    for (std::size_t k = 0; k < loops[m].keyframes.size(); ++k) {
      c.push_back({loops[m].keyframes[k].t_s, loops[m].keyframes[k].tracked,
                   g.graph.pose(g.keyframe_vertex[m][k]).pose});
    }
    std::stable_sort(c.begin(), c.end(), [](const PoseCorrection& a, const PoseCorrection& b) {
      return a.t_s < b.t_s;
    });
    out.corrected[members[m]] = correct_trajectory(tracked[m], c);
    first_passage += sequences[m].size();
  }
}

// The group solved again with its laser loops (non-linear graph with keyframes); on success
// the graph, the solve and the members' corrected trajectories are replaced.
void close_laser_loops(const std::vector<RobotLog>& robots,
                       const std::vector<std::size_t>& members,
                       const std::vector<TagPassages>& sequences,
                       const std::vector<std::vector<StampedPose>>& tracked,
                       const TagSlamConfig& config,
                       TagGraph& g,
                       SolveSummary& summary,
                       LaserLoopSummary& loops_summary,
                       TeamSlamResult& out) {
  std::vector<SequenceLoops> loops =
      laser_loops_of(robots, members, sequences, out, config.laser_loops, loops_summary);
  if (loop_count(loops) == 0) return;
  TagSlamConfig nonlinear = config;
  nonlinear.variant = Variant::kNonlinear;
  std::optional<LoopSolve> solved =
      solve_with_loops(sequences, loops, nonlinear, loops_summary.dropped);
  if (!solved) return;
  loops_summary.accepted = loop_count(loops);
  correct_with_loops(solved->graph, members, sequences, loops, tracked, nonlinear, out);
  g = std::move(solved->graph);
  summary = solved->summary;
}

// Optimises one group and corrects its robots' trajectories (already in the group frame).
void solve_group(const std::vector<RobotLog>& robots,
                 const std::vector<std::size_t>& members,
                 const std::vector<TagPassages>& sequences,
                 const TagSlamConfig& config,
                 TeamSlamResult& out) {
  TagGraph g = config.variant == Variant::kLinear
                   ? build_linear_tag_graph(sequences, config.graph)
                   : build_nonlinear_tag_graph(sequences, config.graph);
  TagPassages all;
  for (const TagPassages& s : sequences) all.insert(all.end(), s.begin(), s.end());
  if (g.loop_closures == 0 && !all.empty()) {
    out.notes.push_back("robots " + names_of(robots, members) +
                        ": no tag was passed twice, no loop to close; the correction leaves the "
                        "trajectories as tracked");
  }
  SolveSummary summary;
  if (g.tag_order.size() >= 2 || (config.variant == Variant::kNonlinear && !all.empty())) {
    summary = solve_tag_graph(g, config);
  }
  out.group_solve.push_back(summary);
  out.group_tags.push_back(read_tags(g, all, summary.solved && config.tag_covariances));
  if (!summary.solved) {
    out.group_laser_loops.emplace_back();
    const std::string why = !summary.message.empty() ? summary.message
                            : all.empty()            ? "no tag was passed"
                                                     : "only one tag was passed";
    out.notes.push_back("robots " + names_of(robots, members) + ": nothing optimised (" + why +
                        "); trajectories as tracked");
    out.group_graphs.push_back(std::move(g));
    return;
  }
  std::vector<std::vector<StampedPose>> tracked;  // in the group frame
  for (const std::size_t r : members) tracked.push_back(std::move(out.corrected[r]));
  std::size_t first_passage = 0;
  for (std::size_t m = 0; m < members.size(); ++m) {
    const std::vector<PoseCorrection> c =
        passage_corrections(g, sequences[m], config, first_passage);
    out.corrected[members[m]] = correct_trajectory(tracked[m], c);
    first_passage += sequences[m].size();
  }
  LaserLoopSummary loops_summary;
  if (config.laser_loops.enabled) {
    close_laser_loops(robots, members, sequences, tracked, config, g, summary, loops_summary, out);
    out.group_solve.back() = summary;
    out.group_tags.back() = read_tags(g, all, summary.solved && config.tag_covariances);
  }
  out.group_laser_loops.push_back(loops_summary);
  out.group_graphs.push_back(std::move(g));
}

}  // namespace

TeamSlamResult run_team_tag_slam(const std::vector<RobotLog>& robots, const TagSlamConfig& config) {
  config.validate();
  TeamSlamResult out;
  std::vector<TagPositions> tags;
  for (const RobotLog& r : robots) tags.push_back(first_positions(r, config.graph));
  group_robots(tags, out);
  for (std::size_t r = 0; r < robots.size(); ++r) {
    out.corrected.push_back(shifted(robots[r].tracked, out.initial_offset[r]));
  }
  for (const std::vector<std::size_t>& members : out.groups) {
    std::vector<TagPassages> sequences;
    for (const std::size_t r : members) {
      sequences.push_back(shifted(robots[r].passages, out.initial_offset[r]));
    }
    solve_group(robots, members, sequences, config, out);
  }
  if (out.groups.size() > 1) {
    std::string text = "the runs share no tag across " + std::to_string(out.groups.size()) +
                       " groups, merged into separate maps:";
    for (const auto& g : out.groups) text += " [" + names_of(robots, g) + "]";
    out.notes.push_back(text);
  }
  return out;
}

}  // namespace rfidslam::tags
