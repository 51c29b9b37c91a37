#include "rfidslam/experiments/demo_steps.hpp"

#include <cstdio>
#include <stdexcept>

#include "rfidslam/experiments/explore_outputs.hpp"
#include "rfidslam/experiments/fingerprint_outputs.hpp"
#include "rfidslam/experiments/kleiner.hpp"
#include "rfidslam/experiments/tag_slam_outputs.hpp"
#include "rfidslam/experiments/tracking_experiments.hpp"
#include "rfidslam/experiments/vorst.hpp"

namespace rfidslam::experiments {
namespace {

// "mean (max max)" of position errors [m], as the report's tables show them.
std::string metres(const eval::ErrorStats& s) {
  char text[64];
  std::snprintf(text, sizeof text, "%.3f (max %.3f)", s.mean, s.max);
  return text;
}

std::string metres(const std::optional<TrajectoryErrors>& e) {
  return e ? metres(e->position_m) : "-";
}

}  // namespace

void tag_slam_demo_step(viz::DemoState& state) {
  if (!state.world) throw std::logic_error("tag_slam_demo_step needs the world step first");
  const KleinerScenario scenario{.noise = sim::OdometryNoiseLevel::kHigh,
                                 .run_seed = state.config.seed,
                                 .covered_share = 0.8,
                                 .max_tour_m = 200.0,
                                 .return_to_start = true};
  const Run run = simulate_kleiner_run(*state.world, scenario);
  TagSlamPipelineConfig config;
  const TagSlamPipelineResult result =
      run_tag_slam_pipeline({run}, config, &kleiner_slip_models(scenario.noise).tree);
  const std::vector<std::string> pictures =
      write_tag_slam_outputs(state.out_dir / "tag_slam", result, config);
  state.metrics["tag_slam"] = tag_slam_metrics(result, config);

  const RobotOutcome& robot = result.robots.front();
  const std::size_t loops =
      result.team.group_graphs.empty() ? 0 : result.team.group_graphs.front().loop_closures;
  viz::Section section{"Tag SLAM (Kleiner 2006)", {}};
  section.blocks.push_back(viz::Paragraph{
      "The Kleiner robot (HF reader and tag dropper, laser, IMU, high odometry noise) drove a "
      "search tour and back along it to its start, dropped " +
      std::to_string(run.hf_drops.size()) + " tags and passed tags " +
      std::to_string(robot.track.tag_passages.size()) +
      " times, " + std::to_string(loops) +
      " of them closing a loop. The EKF tracked it; linear Lu & Milios on the tag graph "
      "corrected the trajectory and the map was rebuilt from it. Errors after rigid alignment "
      "to ground truth, in metres."});
  section.blocks.push_back(
      viz::Table{{"trajectory", "mean position error [m]"},
                 {{"raw odometry", metres(robot.odometry_errors)},
                  {"EKF (odometry, IMU, slip detector, scan matching)", metres(robot.tracked_errors)},
                  {"corrected by tag SLAM", metres(robot.corrected_errors)}},
                 "All outputs are in tag_slam/."});
  for (const std::string& notes : result.team.notes)
    section.blocks.push_back(viz::Paragraph{notes});
  for (const std::string& picture : pictures) {
    section.blocks.push_back(viz::Image{"tag_slam/" + picture, picture});
  }
  state.report.sections.push_back(std::move(section));
}

void fingerprints_demo_step(viz::DemoState& state) {
  // Vorst's robot on the fourth of the 13 tours (~125 m, with loops) of the 195 m^2 shelf world.
  const VorstTourSpec spec{.tour = 3, .seed = state.config.seed};
  const Run run = simulate_vorst_tour(spec);
  const FingerprintOutcome outcome = run_fingerprint_outcome(run, spec.pipeline);
  write_fingerprint_outputs(state.out_dir / "fingerprints", run, outcome);
  state.metrics["fingerprints"] = fingerprint_metrics(outcome);

  viz::Section section{"UHF fingerprint SLAM (Vorst 2010)", {}};
  std::string text = "The Vorst robot (4 UHF antennas, odometry) drove a tour of " +
                     std::to_string(run.uhf_inquiries.size()) + " inquiries through a shelf " +
                     "world; " + std::to_string(outcome.result.loop_closures.size()) +
                     " loop closures were inferred from the fingerprints (posterior >= " +
                     std::to_string(spec.pipeline.posterior_threshold).substr(0, 4) + ").";
  section.blocks.push_back(viz::Paragraph{text});
  if (outcome.metrics) {
    section.blocks.push_back(viz::Table{
        {"trajectory", "mean residual error [m]"},
        {{"odometry", metres(outcome.metrics->odometry_m)},
         {"fingerprint estimate", metres(outcome.metrics->estimate_m)}},
        "After rigid alignment to ground truth; " +
            std::to_string(outcome.metrics->false_loops) +
            " false loop closures. All outputs are in fingerprints/."});
  }
  section.blocks.push_back(viz::Image{"fingerprints/trajectory.png", "trajectory.png"});
  state.report.sections.push_back(std::move(section));
}

std::vector<viz::DemoStep> mission_demo_steps() {
  std::vector<viz::DemoStep> steps = viz::default_demo_steps();
  steps.push_back({"simulate, track and tag SLAM", tag_slam_demo_step});
  steps.push_back({"UHF fingerprint SLAM", fingerprints_demo_step});
  steps.push_back({"team exploration through RFID tags", team_exploration_demo_step});
  return steps;
}

}  // namespace rfidslam::experiments
