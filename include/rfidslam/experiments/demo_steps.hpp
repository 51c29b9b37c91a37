// Demo steps beyond the world (viz/demo.hpp): they need the estimators, so they live here.
#pragma once

#include <vector>

#include "rfidslam/viz/demo.hpp"

namespace rfidslam::experiments {

/// Simulates the Kleiner robot on the demo's world (search tour, tag drops), tracks it, runs
/// tag SLAM, writes the outputs of `rfidslam slam tags` into tag_slam/, and adds the
/// "Tag SLAM" report section and metrics["tag_slam"].
void tag_slam_demo_step(viz::DemoState& state);

/// Simulates the Vorst robot on a ~125 m tour of the 195 m^2 UHF shelf world, runs the
/// fingerprint pipeline, writes the outputs of `rfidslam slam fingerprints` into
/// fingerprints/, and adds the "UHF fingerprint SLAM" section and metrics["fingerprints"].
void fingerprints_demo_step(viz::DemoState& state);

/// The steps of `rfidslam demo`: the world steps, tag SLAM, fingerprints, team exploration.
std::vector<viz::DemoStep> mission_demo_steps();

}  // namespace rfidslam::experiments
