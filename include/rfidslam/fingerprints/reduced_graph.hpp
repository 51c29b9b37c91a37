// A reduced pose graph for long runs (cf. Johannsson, Kaess, Fallon, Leonard, "Temporally
// scalable visual SLAM using a reduced pose graph", ICRA 2013): a keyframe that closes a loop
// to an earlier one re-uses that keyframe's place instead of becoming a vertex of its own, so
// the graph solved grows with the area covered, not with the time spent in it. Afterwards every
// keyframe is placed from its place and the whole keyframe graph relaxed (relax_keyframes), in
// which every loop is judged as before.
//
//   const std::vector<KeyframePlace> places = assign_places(keyframe_graph, loops.size());
//   graph::PoseGraph reduced = build_reduced_graph(keyframe_graph, places);
//   ... optimise reduced ...
//   place_keyframes(reduced, places, keyframe_graph);
//   relax_keyframes(keyframe_graph, sweeps);
#pragma once

#include <cstddef>
#include <vector>

#include "rfidslam/core/pose2.hpp"
#include "rfidslam/core/types.hpp"
#include "rfidslam/graph/pose_graph.hpp"

namespace rfidslam::fingerprints {

/// Where keyframe vertex n of a keyframe graph lives in the reduced graph: T_n = T_place O_n.
struct KeyframePlace {
  std::size_t place = 0;             ///< vertex (position in the keyframe graph) of the place
  Pose2 offset;                      ///< O_n; identity for a place's own keyframe
  Cov3 covariance = Cov3::Zero();    ///< of O_n (the loop edges it was composed from)
  bool merged = false;               ///< joined an earlier keyframe's place
};

/// Places of the vertices of `keyframe_graph` (poses in ascending id; its last `loops` pose
/// edges the loop edges, each from the earlier keyframe b to the later a, with
/// T_b^-1 T_a = measurement). In order: a keyframe with loop edges from earlier keyframes joins
/// the place of the one whose composed offset has the smallest covariance (trace; ties: the
/// earlier edge), O_a = O_b z; else it is a place of its own.
std::vector<KeyframePlace> assign_places(const graph::PoseGraph& keyframe_graph,
                                         std::size_t loops);

/// The graph of the places: a vertex per place at its keyframe's pose (fixed as in the keyframe
/// graph), and each edge u -> v of the keyframe graph moved to their places, T_pu^-1 T_pv =
/// O_u z O_v^-1, covariance the edge's plus both offsets' (frames neglected, as the keyframe
/// graph's composed odometry does); edges within one place (the merging loops among them) are
/// dropped.
graph::PoseGraph build_reduced_graph(const graph::PoseGraph& keyframe_graph,
                                     const std::vector<KeyframePlace>& places);

/// Sets every keyframe vertex to T_place O_n from the (optimised) reduced graph.
void place_keyframes(const graph::PoseGraph& reduced, const std::vector<KeyframePlace>& places,
                     graph::PoseGraph& keyframe_graph);

/// Block Gauss-Seidel on the whole keyframe graph from its current poses (the placed ones):
/// `sweeps` passes in vertex order, each moving every free vertex by one Gauss-Newton step on
/// its own edges with its neighbours held. The reduced solve fixes what is far-reaching (the
/// places), the sweeps the local rest, as the smoother of a two-level multigrid: each sweep
/// costs O(edges). Least squares: a robust kernel of the optimiser does not act here.
/// Returns the keyframe graph's chi2 after the last sweep.
double relax_keyframes(graph::PoseGraph& keyframe_graph, std::size_t sweeps);

}  // namespace rfidslam::fingerprints
