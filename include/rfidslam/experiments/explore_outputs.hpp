// The files of one team exploration run (`rfidslam explore` and the demo's team exploration):
// metrics.json, coverage.csv, map.png (team map, every robot's path, tags, victims) and
// replay.html (time slider); and the demo step that runs a small team.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "rfidslam/explore/team_exploration.hpp"
#include "rfidslam/viz/demo.hpp"
#include "rfidslam/world/world.hpp"

namespace rfidslam::experiments {

/// What the run was, for metrics.json.
struct ExploreRunInfo {
  std::string world;  ///< name or path of the world
  explore::ExploreConfig config;
  std::uint64_t seed = 0;
};

/// The metrics.json object of a run: summary, per robot, victims, tag reads by status,
/// explored area over time, the main config values.
nlohmann::ordered_json exploration_metrics(const ExploreRunInfo& info,
                                           const explore::ExplorationResult& result);

/// Writes metrics.json, coverage.csv, map.png and replay.html into dir (which must exist).
/// Returns the metrics object.
nlohmann::ordered_json write_exploration_outputs(const std::filesystem::path& dir,
                                                 const ExploreRunInfo& info,
                                                 const explore::ExplorationResult& result,
                                                 const world::World& world);

/// Demo step: three robots coordinated through RFID tags explore the demo's building (a few
/// seconds); writes the run's files into exploration/ and adds the "Team exploration"
/// report section and metrics["exploration"]. Needs the world step first.
void team_exploration_demo_step(viz::DemoState& state);

}  // namespace rfidslam::experiments
