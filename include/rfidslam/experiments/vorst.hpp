// Vorst & Zell's experiments (ICRA 2010, Tables I-III) on simulated tours: one tour of the
// "vorst" robot through a 195 m^2 shelf world with ~400 tags (or a world from a map file),
// the pipeline at several posterior thresholds, the errors against truth; and the tables
// built from many tours, printed next to the paper's numbers.
// Lives in experiments because it drives sim, world and eval; the pipeline needs none of them.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "rfidslam/core/run_data.hpp"
#include "rfidslam/fingerprints/config.hpp"
#include "rfidslam/sim/tour.hpp"
#include "rfidslam/world/world.hpp"

namespace rfidslam::experiments {

/// One tour of the experiment.
struct VorstTourSpec {
  std::size_t tour = 0;                 ///< 0..12: sim::vorst_tours, 68 .. 295 m
  std::uint64_t seed = 1;               ///< simulation noise (odometry, detection draws)
  std::uint64_t world_seed = 2010;      ///< generated world, its tags, the tours
  double free_area_m2 = 195.0;          ///< generated world's free area
  /// If set: this world (with its UHF tags placed) instead of the generated one.
  std::shared_ptr<const world::World> world;
  double power_reduction_db = 0.0;      ///< below full power (1 W)
  sim::WanderConfig wander;  ///< lateral wander of the tours (default off: planned paths)
  std::vector<double> thresholds = {0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
  fingerprints::FingerprintConfig pipeline;
  double false_loop_m = 1.0;            ///< a constraint is false if its poses lie farther apart
};

/// The simulated run of a spec (world, tour, robot, power), deterministic in the spec.
Run simulate_vorst_tour(const VorstTourSpec& spec);

/// Runs one tour and returns named numbers: "length_m", "inquiries", "tags_per_inquiry",
/// "max_tags_per_inquiry", "training_vectors", "odometry_mean_m" (..._std_m, _median_m, _max_m),
/// and per threshold p (as "p0.80_"): "mean_m", "std_m", "median_m", "max_m", "loops",
/// "false_loops", "loop_error_m", "loop_error_deg", "loop_error_along_m", "loop_error_lateral_m"
/// (mean |x| and |y| of the constraints' true displacement in the earlier pose's frame),
/// "tag_error_mean_m", "tag_error_median_m" (map_tags on the estimate, against the tags'
/// truth), "rejected_loops",
/// "rejected_false_loops"; diagnostics against truth: "read_distance_median_m" and
/// "read_distance_p90_m" (antenna-tag distance per detection), "true_revisits",
/// "p1_true_distance_m" (mean true distance of the pairs with posterior 1) and per threshold
/// "candidates", "candidate_precision" (share in the LC+ label region in truth),
/// "revisit_recall" (share of true revisits with a candidate < false_loop_m away),
/// "loop_weight_true", "loop_weight_false" (the robust kernel's rho'(chi2) of the kept loop
/// edges at the optimum; 1 without a kernel), "loop_weight_true_min", "loop_weight_false_max"
/// (lowest true / highest false of them), "effective_false_loops" (weight >= 0.5),
/// "pruned_loops", "pruned_false_loops" (removed by config.loop_min_kernel_weight);
/// "near_revisits" (inquiries with an earlier pose the travel rule allows, heading within the
/// label turn, less than false_loop_m away in truth), "revisit_offset_rms_m" and
/// "revisit_offset_median_m" (their distance to the nearest such pose: at ~0.1 m between
/// inquiries, the lateral offset of the revisit); "seconds".
std::map<std::string, double> run_vorst_tour(const VorstTourSpec& spec);

/// Key of a per-threshold value, e.g. threshold_key(0.8, "mean_m") = "p0.80_mean_m".
std::string threshold_key(double threshold, const std::string& name);

/// Markdown tables from the values of many tours (one map per tour), next to the paper's.
/// Table I: per threshold, mean +- std, median and max over the tours' mean residual errors.
std::string vorst_table1(const std::vector<std::map<std::string, double>>& tours,
                         const std::vector<double>& thresholds);
/// Table II: per threshold, the mean translational and rotational error of the inferred
/// constraints and their mean number per tour.
std::string vorst_table2(const std::vector<std::map<std::string, double>>& tours,
                         const std::vector<double>& thresholds);
/// Table III: per power reduction [dB], the Table I statistics at `threshold` and the mean
/// number of tags per inquiry.
std::string vorst_table3(const std::map<double, std::vector<std::map<std::string, double>>>& by_power,
                         double threshold = 0.8);

/// One wander setting's runs: tours 0-6 per power reduction [dB] (Table III) and the 13 tours
/// at full power (Table I).
struct VorstWanderRuns {
  std::map<double, std::vector<std::map<std::string, double>>> by_power;
  std::vector<std::map<std::string, double>> full_power;
};
/// The wander sweep as two tables, per wander sigma [m]: Table III's rows at `threshold` with
/// the diagnostics against truth (averaged over the tours that have the quantity) and the lateral
/// offset at revisits, and Table I's row at `threshold` with the false closures kept.
std::string vorst_wander_table(const std::map<double, VorstWanderRuns>& by_wander,
                               double threshold = 0.8);

}  // namespace rfidslam::experiments
