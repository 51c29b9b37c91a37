#include "rfidslam/tags/team.hpp"

#include <map>
#include <queue>
#include <set>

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
    const std::string why = !summary.message.empty() ? summary.message
                            : all.empty()            ? "no tag was passed"
                                                     : "only one tag was passed";
    out.notes.push_back("robots " + names_of(robots, members) + ": nothing optimised (" + why +
                        "); trajectories as tracked");
    out.group_graphs.push_back(std::move(g));
    return;
  }
  std::size_t first_passage = 0;
  for (std::size_t m = 0; m < members.size(); ++m) {
    const std::vector<PoseCorrection> c =
        passage_corrections(g, sequences[m], config, first_passage);
    out.corrected[members[m]] = correct_trajectory(out.corrected[members[m]], c);
    first_passage += sequences[m].size();
  }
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
