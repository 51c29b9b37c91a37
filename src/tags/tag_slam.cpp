#include "rfidslam/tags/tag_slam.hpp"

#include <unordered_map>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/graph/linear_solve.hpp"
#include "rfidslam/graph/marginals.hpp"

namespace rfidslam::tags {
SolveSummary solve_tag_graph(TagGraph& g, const TagSlamConfig& config) {
  SolveSummary s;
  if (config.variant == Variant::kLinear) {
    const graph::LinearSolveResult r = graph::solve_linear_positions(g.graph);
    s = {r.solved, 1, r.initial_chi2, r.final_chi2, r.seconds, r.message};
    if (r.solved && config.optimizer.robust.type != graph::RobustKernelType::kNone) {
      // Robust: iteratively reweighted from the least-squares solution (edges whose slip the
      // tracker missed carry errors far beyond their covariance).
      const graph::OptimizeResult o = graph::optimize(g.graph, config.optimizer);
      s = {o.converged,  1 + o.iterations,      r.initial_chi2,
           o.final_chi2, r.seconds + o.seconds, o.message};
    }
  } else {
    const graph::OptimizeResult r = graph::optimize(g.graph, config.optimizer);
    s = {r.converged, r.iterations, r.initial_chi2, r.final_chi2, r.seconds, r.message};
  }
  return s;
}

std::vector<PoseCorrection> passage_corrections(const TagGraph& g,
                                                const TagPassages& passages,
                                                const TagSlamConfig& config,
                                                std::size_t first_passage) {
  std::vector<PoseCorrection> out;
  for (std::size_t k = 0; k < passages.size(); ++k) {
    const Pose2& tracked = passages[k].pose.pose;
    Pose2 corrected;
    if (config.variant == Variant::kLinear) {
      const Vec2 tag = g.graph.point(g.tag_vertex.at(passages[k].tag)).position;
      corrected = Pose2(tag - tracked.rotation() * config.graph.antenna_offset_m, tracked.yaw());
    } else {
      corrected = g.graph.pose(g.passage_vertex[first_passage + k]).pose;
    }
    out.push_back({passages[k].t_s, tracked, corrected});
  }
  return out;
}

void TagSlamConfig::validate() const {
  graph.validate();
  optimizer.validate();
  laser_loops.validate();
}

std::vector<TagEstimate> read_tags(const TagGraph& g,
                                   const TagPassages& passages,
                                   bool covariances) {
  std::unordered_map<TagId, std::size_t> count;
  for (const TagPassage& p : passages) ++count[p.tag];
  std::vector<TagEstimate> tags;
  std::vector<VertexId> ids;
  for (const TagId tag : g.tag_order) {
    const VertexId id = g.tag_vertex.at(tag);
    ids.push_back(id);
    tags.push_back({tag, g.graph.point(id).position, Cov2::Zero(), count[tag]});
  }
  if (covariances && !ids.empty()) {
    const std::vector<graph::Marginal> m = graph::marginal_covariances(g.graph, ids);
    for (std::size_t i = 0; i < tags.size(); ++i) tags[i].cov = m[i].covariance;
  }
  return tags;
}

TagSlamResult run_tag_slam(const std::vector<StampedPose>& tracked,
                           const TagPassages& passages,
                           const TagSlamConfig& config) {
  config.validate();
  TagSlamResult result;
  result.corrected = tracked;
  result.graph = config.variant == Variant::kLinear
                     ? build_linear_tag_graph(passages, config.graph)
                     : build_nonlinear_tag_graph(passages, config.graph);
  const std::size_t tags = result.graph.tag_order.size();
  if (tags == 0) {
    result.notes.push_back("no tag was passed: the tracked trajectory is returned unchanged");
    return result;
  }
  if (tags == 1 && config.variant == Variant::kLinear) {
    result.notes.push_back("only one tag was passed: nothing to correct");
    result.tags = read_tags(result.graph, passages, false);
    return result;
  }
  if (result.graph.loop_closures == 0) {
    result.notes.push_back(
        "no tag was passed twice: no loop to close, the correction leaves the trajectory as "
        "tracked");
  }
  result.solve = solve_tag_graph(result.graph, config);
  if (!result.solve.solved) {
    result.notes.push_back("graph optimisation failed: " + result.solve.message +
                           "; the tracked trajectory is returned");
    result.tags = read_tags(result.graph, passages, false);
    return result;
  }
  result.optimized = true;
  result.tags = read_tags(result.graph, passages, config.tag_covariances);
  result.corrections = passage_corrections(result.graph, passages, config);
  result.corrected = correct_trajectory(tracked, result.corrections);
  return result;
}

}  // namespace rfidslam::tags
