// RFID tag SLAM of one robot (Kleiner et al. 2006): build the tag graph from the tag
// passages, optimise it with Lu & Milios (linear, orientation from the IMU; or non-linear),
// and correct the tracked trajectory from the optimised tags.
#pragma once

#include <string>
#include <vector>

#include "rfidslam/core/run_data.hpp"
#include "rfidslam/graph/optimizer.hpp"
#include "rfidslam/tags/correction.hpp"
#include "rfidslam/tags/tag_graph.hpp"

namespace rfidslam::tags {

enum class Variant { kLinear, kNonlinear };

struct TagSlamConfig {
  Variant variant = Variant::kLinear;
  TagGraphConfig graph;
  /// Options of the non-linear optimisation (the linear variant is one sparse solve; with a
  /// robust kernel set here it is then reweighted by optimize() from that solution).
  graph::OptimizerConfig optimizer;
  bool tag_covariances = true;  ///< compute the marginal covariance of every tag
  /// Loops from the laser (run_team_tag_slam with the robots' scans; run_tag_slam has none).
  LaserLoopConfig laser_loops;
  void validate() const;
};

/// A tag's estimated position.
struct TagEstimate {
  TagId tag;
  Vec2 position = Vec2::Zero();
  Cov2 cov = Cov2::Zero();  ///< marginal covariance (zero for the fixed gauge tag)
  std::size_t passages = 0;
};

/// How the graph optimisation went (either variant).
struct SolveSummary {
  bool solved = false;
  int iterations = 0;  ///< 1 for the linear variant
  double initial_chi2 = 0.0;
  double final_chi2 = 0.0;
  double seconds = 0.0;  ///< optimisation only
  std::string message;   ///< why not solved
};

struct TagSlamResult {
  std::vector<TagEstimate> tags;            ///< in order of first passage
  std::vector<StampedPose> corrected;       ///< the corrected trajectory
  std::vector<PoseCorrection> corrections;  ///< per passage: tracked and corrected pose
  TagGraph graph;                           ///< the graph, holding the optimised estimate
  SolveSummary solve;
  bool optimized = false;          ///< false when there was nothing to optimise (see notes)
  std::vector<std::string> notes;  ///< e.g. "no tag was passed twice: no loop to close"
};

/// Runs tag SLAM on one robot's tracked trajectory and tag passages. Never throws for
/// degenerate input (no tags, one tag, no loop): the tracked trajectory is returned and the
/// notes say why. Throws ConfigError for an invalid config.
TagSlamResult run_tag_slam(const std::vector<StampedPose>& tracked,
                           const TagPassages& passages,
                           const TagSlamConfig& config);

/// Optimises a tag graph in place with the configured variant.
SolveSummary solve_tag_graph(TagGraph& graph, const TagSlamConfig& config);

/// The tracked and corrected robot pose at each passage of one sequence, from an optimised
/// graph. Linear: the optimised tag position minus the antenna offset, with the tracked yaw
/// (orientation is known). Non-linear: the optimised passage pose; `first_passage` is the index
/// of the sequence's first passage among the graph's passage vertices.
std::vector<PoseCorrection> passage_corrections(const TagGraph& graph,
                                                const TagPassages& passages,
                                                const TagSlamConfig& config,
                                                std::size_t first_passage = 0);

/// The tag estimates held by an optimised tag graph (covariances if requested).
std::vector<TagEstimate> read_tags(const TagGraph& graph,
                                   const TagPassages& passages,
                                   bool covariances);

}  // namespace rfidslam::tags
