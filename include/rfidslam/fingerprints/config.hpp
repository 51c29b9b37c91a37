// Every parameter of the Vorst & Zell (ICRA 2010) fingerprint pipeline in one struct, with the
// paper's defaults: combination (Eq. 2-3), training pairs and labels (Eq. 6), k-NN (Eq. 7-8),
// loop-closure candidates and screening (Sect. IV-C), and the odometry motion model.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rfidslam/core/angle.hpp"
#include "rfidslam/graph/optimizer.hpp"

namespace rfidslam::fingerprints {

/// How loop-closure candidate pairs are enumerated.
enum class CandidateSearch {
  kExhaustive,     ///< every pair >= min_loop_travel_m apart (the paper; quadratic)
  kInvertedIndex,  ///< top-k per query by summed per-antenna cosine, via (tag, antenna) postings
};

struct FingerprintConfig {
  // Combination of successive fingerprints, Eq. (2)-(3).
  double combine_distance_m = 1.0;                ///< theta_d [m]
  double combine_rotation_rad = deg_to_rad(30.0); ///< theta_r [rad]

  // Self-supervised training pairs, Sect. IV-B.1 and Eq. (6).
  double training_max_travel_m = 10.0;   ///< pairs less than this apart in travelled distance
  double label_max_distance_m = 0.5;     ///< LC+ if odometric |delta d| < this [m]
  double label_max_rotation_rad = deg_to_rad(30.0);  ///< and |delta theta| <= this [rad]
  bool remove_positive_outliers = true;  ///< drop LC+ samples with a scaled entry of -1
  std::size_t max_training_samples = 0;  ///< 0: all pairs (paper); else a seeded sample
  std::uint64_t seed = 2010;             ///< for the training sample

  // Classifier, Eq. (7)-(8).
  std::size_t k = 16;  ///< neighbours

  // Covariance table, Sect. IV-B.3.
  std::size_t covariance_min_samples = 10;  ///< a posterior bin with fewer borrows neighbours'
  /// Floor of each translational std [m]: the per-axis spread of a position uniform in the
  /// LC+ label's 0.5 m disc (0.5 / 2 m). The table's lateral std is ~0 (same-pass neighbours);
  /// true loop closures are off sideways by up to the label's radius.
  double covariance_min_sigma_m = 0.25;
  /// Floor of the rotational std [rad]: the spread of a turn uniform within the LC+ label's
  /// +-30 deg (30 / sqrt 3 deg). The LC+ training pairs are all neighbours on one pass (same
  /// heading: table std ~5 deg), while true loop closures meet at up to the label's 30 deg
  /// (measured rms 12-14 deg), so the table alone makes the loop edges' yaw far too tight.
  double covariance_min_sigma_rad = deg_to_rad(30.0) / 1.7320508075688772;
  /// Second moment about zero (the loop edge's measurement) rather than about the bin's mean:
  /// the LC+ pairs' mean offset (~0.2-0.4 m ahead, the later fingerprint of a pair) is error
  /// the zero measurement makes, so it belongs in the edge's covariance.
  bool covariance_about_zero = true;

  // Loop-closure candidates and screening, Sect. IV-C.
  double min_loop_travel_m = 20.0;   ///< |d_i - d_j| >= this [m]
  double posterior_threshold = 0.8;  ///< theta_p
  double screening_window_m = 1.0;   ///< theta_w [m]
  CandidateSearch search = CandidateSearch::kExhaustive;
  /// Beyond the paper: after optimising, the loop edge with the largest chi2 (e^T Omega e) is
  /// dropped while that chi2 exceeds this, and the graph re-optimised from odometry; 0: off
  /// (the paper). 16.27 is chi2(3 dof) at 0.999: a loop the odometry and the other loops
  /// cannot agree with at 3.3 sigma.
  double loop_max_chi2 = 16.27;
  /// Beyond the paper, with a robust kernel on the loop edges (optimizer.robust): after the
  /// robust optimisation (and the chi2 check), every loop edge whose kernel weight rho'(chi2)
  /// at the optimum is below this is removed (FingerprintSlamResult::pruned_loop_closures) and
  /// the graph solved again without it, until none is; 0: off (a down-weighted edge stays in
  /// the graph). 0.05 is DCS (phi 1) at chi2 7.94, about chi2(3 dof) at 0.95: the map world's
  /// near-miss false closures end at weight <= 0.021 (chi2 >= 12.8), its true ones at 0.8-0.9
  /// on average (docs/fingerprints.md, session 6). No effect without a kernel.
  double loop_min_kernel_weight = 0.05;
  /// Beyond the paper: candidates need this many sequence-consistent neighbours
  /// (supported_candidates) before screening; 0: off (the paper). The vorst experiments use 1
  /// (docs/fingerprints.md: it removes most of the map world's near-miss false closures).
  std::size_t support_min = 0;
  double support_min_offset_m = 1.0;   ///< neighbours at least this far along i [m]
  double support_max_offset_m = 3.0;   ///< and at most this far [m]
  double support_tolerance_m = 0.6;    ///< displacement i -> i' vs j -> j' [m]
  // Inverted-index defaults: measured loop recall 0.98 of the exhaustive search's closures
  // (docs/benchmarks.md, fingerprints, session 3).
  std::size_t index_candidates_per_query = 4;  ///< inverted index: pairs kept per fingerprint
  std::size_t index_max_posting = 1024;  ///< inverted index: latest postings per (tag, antenna)
  double index_visit_window_m = 2.0;    ///< inverted index: partners this far apart in travel [m]
  double index_min_score = 0.0;  ///< inverted index: partners need sum_a cos_a >= this [0, A]
  /// inverted index: entries with weight / norm of their antenna vector below this are neither
  /// posted nor looked up (the faint edge of a lobe; 0: all, the exact summed cosine)
  double index_min_weight = 0.0;
  /// inverted index: only every stride-th fingerprint is indexed and queried (successive
  /// combined fingerprints overlap; screening keeps one loop per theta_w anyway)
  std::size_t index_stride = 1;
  /// inverted index, coarse-to-fine (cf. Cartographer matching nodes against submaps): only
  /// every such fingerprint is posted; each partner the query finds is then replaced by the
  /// best of its neighbours within the stride by the exact summed cosine (refine_partners).
  /// Unlike index_stride, every fingerprint is still queried and every one can be a partner.
  std::size_t index_coarse_stride = 1;

  // Online mode: re-train when the training rows have grown by this factor.
  double online_refit_growth = 1.25;

  // Tag mapping: a detection places the tag this far along the antenna's boresight.
  double tag_boresight_range_m = 1.0;  ///< [m]

  // Odometry edges: motion-model standard deviations, growing with sqrt of the increment.
  double odometry_sigma_xy_per_sqrt_m = 0.05;      ///< [m / sqrt(m)]
  double odometry_sigma_yaw_per_sqrt_m = 0.02;     ///< [rad / sqrt(m)]
  double odometry_sigma_yaw_per_sqrt_rad = 0.05;   ///< [rad / sqrt(rad)]
  double odometry_min_sigma_xy_m = 0.005;          ///< floor [m]
  double odometry_min_sigma_yaw_rad = 0.002;       ///< floor [rad]

  // Optimisation of the pose graph.
  /// 0: one vertex per inquiry (paper). Else a keyframe graph (scale): vertices at inquiry 0,
  /// the last, every loop-closure node and the first inquiry past each further spacing of
  /// travel [m]; odometry composed between them; the other inquiries' poses interpolated.
  double graph_keyframe_spacing_m = 0.0;
  /// Keyframe graph only. false: every keyframe is a vertex. true (scale): a reduced pose graph
  /// (reduced_graph.hpp, cf. Johannsson et al. ICRA 2013): a keyframe closing a loop to an
  /// earlier one joins that one's place, so the graph solved grows with the area, not the
  /// time; every keyframe is then placed from its place, the whole keyframe graph relaxed by
  /// graph_relax_sweeps Gauss-Seidel sweeps, and the loops judged in it.
  bool graph_reduced = false;
  std::size_t graph_relax_sweeps = 50;  ///< reduced graph: Gauss-Seidel sweeps afterwards
  /// reduced graph: then at most this many dog-leg iterations on the whole keyframe graph from
  /// the relaxed poses (0: none; each is one factorisation of the keyframe graph)
  int graph_polish_iterations = 0;
  /// Initial estimate of the optimiser. false: the odometry (paper). true (scale): spanning
  /// tree, then orientations, then positions linearly (graph::initialize_orientation_first), which
  /// survives a heading drift of many turns over a long run.
  bool graph_orientation_first = false;
  /// The graph back end's options. Paper: no kernel; a kernel set here acts on loop edges only
  /// (odometry edges join consecutive ids, which odometry_exempt leaves plain).
  graph::OptimizerConfig optimizer{
      .robust = {.type = graph::RobustKernelType::kNone, .delta = 1.0, .odometry_exempt = true}};

  /// Throws ConfigError naming every bad field.
  void validate() const;
};

/// The setting for long runs (10^4 inquiries and more; bench/fingerprints_bench.cpp measures it
/// from 10^3 to 10^6): inverted-index candidates (summed-cosine top partners, one per earlier
/// visit, gated), a bounded training sample, a reduced keyframe graph started orientation-first
/// and solved by CHOLMOD. Every other parameter is the paper's.
FingerprintConfig scale_config();

}  // namespace rfidslam::fingerprints
