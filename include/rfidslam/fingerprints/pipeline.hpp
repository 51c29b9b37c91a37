// The whole Vorst & Zell (ICRA 2010) pipeline on one run: fingerprints, combination, the
// self-supervised observation model (training set, k-NN, covariance table), loop-closure
// candidates, screening, the pose graph and its optimisation by the graph back end.
//
//   const FingerprintSlamResult r = run_fingerprint_slam(run, FingerprintConfig{});
//   r.estimate[k] is the corrected pose at inquiry k; r.loop_closures the edges added.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "rfidslam/core/run_data.hpp"
#include "rfidslam/fingerprints/config.hpp"
#include "rfidslam/fingerprints/covariance_table.hpp"
#include "rfidslam/fingerprints/fingerprint.hpp"
#include "rfidslam/fingerprints/knn.hpp"
#include "rfidslam/fingerprints/loop_closure.hpp"
#include "rfidslam/fingerprints/training.hpp"
#include "rfidslam/graph/optimizer.hpp"
#include "rfidslam/graph/pose_graph.hpp"

namespace rfidslam::fingerprints {

/// The observation model learnt from the run itself (Sect. IV-B).
struct ObservationModel {
  TrainingSet training;
  std::optional<KnnClassifier> classifier;  ///< empty when there is no usable training data
  CovarianceTable table;
};

/// A loop-closure edge: the screened candidate and the table entry that gives its covariance.
struct LoopClosure {
  LoopCandidate candidate;
  Cov3 covariance = Cov3::Identity();  ///< of the zero relative pose, (x, y, yaw)
};

/// Seconds of each step (wall clock, or CPU time of all threads in `cpu_times`).
struct StepTimes {
  double fingerprints_s = 0.0;
  double training_s = 0.0;
  double model_s = 0.0;       ///< k-d tree and covariance table
  double candidates_s = 0.0;  ///< pair enumeration
  double classify_s = 0.0;
  double screen_s = 0.0;
  double optimize_s = 0.0;
  double total() const;
};

/// The run turned into combined fingerprints, a model and every pair the model calls LC+ at
/// the lowest allowed threshold (1/2); estimate() then needs only screening and optimisation,
/// so a sweep over theta_p shares the expensive part.
struct PreparedRun {
  std::size_t antennas = 0;
  std::size_t empty_inquiries = 0;  ///< inquiries without any detection
  std::vector<Fingerprint> combined;
  ObservationModel model;
  std::size_t pairs_classified = 0;
  std::vector<LoopCandidate> lc_positive;  ///< all classified pairs with p >= 1/2
  StepTimes times;
  StepTimes cpu_times;  ///< process CPU time (all threads) of each step
  std::vector<std::string> notes;  ///< diagnostics for the tool to show
};

/// The corrected trajectory and what produced it.
struct FingerprintSlamResult {
  std::vector<LoopCandidate> candidates;  ///< p >= theta_p, before screening
  std::vector<LoopClosure> loop_closures; ///< after screening: the graph's loop edges
  /// screened, but dropped as inconsistent (chi2 > config.loop_max_chi2), in order of removal
  std::vector<LoopClosure> rejected_loop_closures;
  /// passed the chi2 check, but the robust kernel weighted them below
  /// config.loop_min_kernel_weight at the optimum: removed, and the graph solved without them
  std::vector<LoopClosure> pruned_loop_closures;
  graph::PoseGraph graph;  ///< optimised; vertex k = inquiry k (keyframe graph: keyframes only)
  /// of the graph solved (config.graph_reduced: the reduced graph's, whose vertices are
  /// `graph_places`; `graph` then holds every keyframe, placed and relaxed)
  graph::OptimizeResult optimization;
  std::size_t graph_places = 0;  ///< vertices solved: graph's, or the reduced graph's places
  std::vector<Pose2> odometry;  ///< odometric pose per inquiry
  std::vector<Pose2> estimate;  ///< optimised pose per inquiry
  std::vector<double> times_s;  ///< inquiry times
  StepTimes times;
  StepTimes cpu_times;  ///< process CPU time (all threads) of each step
};

/// Inverse of a 3x3 covariance or information matrix, symmetrised.
Mat3 symmetric_inverse(const Mat3& m);

/// Motion-model covariance of the odometry increment `delta` (tangent order x, y, yaw).
Cov3 odometry_covariance(const Pose2& delta, const FingerprintConfig& config);

/// Odometry edge k -> k+1 with the motion model's information.
graph::PoseEdge odometry_edge(std::size_t k, const Pose2& delta, const FingerprintConfig& config);
/// Loop edge j -> i: zero relative pose, information = inverse of the table covariance.
graph::PoseEdge loop_edge(const LoopClosure& loop);

/// The k-NN classifier and covariance table on a training set (none without LC+ rows).
ObservationModel fit_model(TrainingSet training, const FingerprintConfig& config);

/// Trains the observation model on combined fingerprints (Sect. IV-B).
ObservationModel train_model(const std::vector<Fingerprint>& combined,
                             const FingerprintConfig& config);

/// Pose graph: vertex k at the odometric pose of fingerprint k (vertex 0 fixed), odometry
/// edges k -> k+1, and a zero-pose edge j -> i per loop closure with its table covariance.
graph::PoseGraph build_pose_graph(const std::vector<Fingerprint>& combined,
                                  const std::vector<LoopClosure>& loops,
                                  const FingerprintConfig& config);

/// Vertices of the keyframe graph (config.graph_keyframe_spacing_m > 0), ascending: 0, the
/// first fingerprint at or beyond each further graph_keyframe_spacing_m of travel since the
/// previous keyframe, and the last fingerprint. Loop-closure nodes are not added (each would be
/// a vertex: at 10^6 inquiries they outnumber the spaced ones); their edges are moved to the
/// nearest keyframes (keyframe_loop_edge).
std::vector<std::size_t> keyframes(const std::vector<Fingerprint>& combined,
                                   const FingerprintConfig& config);

/// The keyframe (of ascending `keys`) nearest to fingerprint k in travel (ties: the earlier).
std::size_t nearest_keyframe(const std::vector<Fingerprint>& combined,
                             const std::vector<std::size_t>& keys, std::size_t k);

/// A loop closure (i, j) as an edge between keyframes b = nearest(j) and a = nearest(i):
/// T_j^-1 T_i = I with T_i = T_a o_i, T_j = T_b o_j (o the odometric offsets from the
/// keyframes) gives the measurement o_j o_i^-1; covariance the table's plus both offsets'
/// motion-model covariances.
graph::PoseEdge keyframe_loop_edge(const std::vector<Fingerprint>& combined,
                                   const std::vector<std::size_t>& keys, const LoopClosure& loop,
                                   const FingerprintConfig& config);

/// Keyframe pose graph: vertex k (the inquiry's index) for each keyframe at its odometric pose
/// (the first fixed), one odometry edge between successive keyframes (the composed increment;
/// covariance the sum of the per-step motion-model covariances, which are isotropic in x, y,
/// so frame-independent; the lever arm of heading noise on later translation is neglected),
/// and a keyframe_loop_edge per loop closure.
graph::PoseGraph build_keyframe_graph(const std::vector<Fingerprint>& combined,
                                      const std::vector<LoopClosure>& loops,
                                      const std::vector<std::size_t>& keys,
                                      const FingerprintConfig& config);

/// Pose of every fingerprint from an optimised keyframe graph: keyframes as optimised; between
/// keyframes a and b, the odometric pose moved by the world-frame correction
/// C = T_opt * T_odo^-1 interpolated (translation and yaw) between C_a and C_b by travel.
std::vector<Pose2> interpolate_keyframes(const std::vector<Fingerprint>& combined,
                                         const graph::PoseGraph& graph,
                                         const std::vector<std::size_t>& keys);

/// Optimises a pose graph with loop edges as estimate() does: with a robust kernel (other than
/// GNC, which does so itself) least squares first, then config.optimizer. A kernel judges each
/// loop edge by its residual at the start, and from the odometry after a long drift every loop
/// looks like an outlier.
graph::OptimizeResult optimize_loop_graph(graph::PoseGraph& graph, const FingerprintConfig& config);

/// What the consistency pass makes of an optimised graph (positions in `loop_edges`).
struct LoopVerdict {
  /// the loop edge with the largest chi2, if that exceeds config.loop_max_chi2 (> 0)
  std::optional<std::size_t> rejected;
  /// else, with a robust kernel and config.loop_min_kernel_weight > 0: every loop edge whose
  /// kernel weight rho'(chi2) is below it, ascending
  std::vector<std::size_t> pruned;
  bool consistent() const { return !rejected && pruned.empty(); }
};

/// The verdict on the loop edges graph.pose_edges()[loop_edges[l]] at the graph's estimate.
LoopVerdict judge_loop_edges(const graph::PoseGraph& graph,
                             const std::vector<std::size_t>& loop_edges,
                             const FingerprintConfig& config);

/// Steps 2-7 on raw fingerprints F_t (in inquiry order) of a robot with `antennas` antennas.
PreparedRun prepare_fingerprints(const std::vector<Fingerprint>& raw, std::size_t antennas,
                                 const FingerprintConfig& config);

/// Steps 1-7 on a run (all but screening and optimisation). Throws std::invalid_argument for
/// unusable runs (no inquiries, no odometry, unknown antennas) and ConfigError for a bad config.
PreparedRun prepare_run(const Run& run, const FingerprintConfig& config);

/// Steps 7-9 at config.posterior_threshold: candidates, screening, pose graph, optimisation.
FingerprintSlamResult estimate(const PreparedRun& prepared, const FingerprintConfig& config);

/// prepare_run then estimate.
FingerprintSlamResult run_fingerprint_slam(const Run& run, const FingerprintConfig& config);

}  // namespace rfidslam::fingerprints
