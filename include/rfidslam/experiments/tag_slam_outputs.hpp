// The files of `rfidslam slam tags`: per robot the tracked and corrected trajectories (TUM),
// the tag map (CSV with covariance), the tag graph (g2o), the occupancy map (map_server YAML +
// PGM), before/after pictures, routes to victims (CSV) and metrics.json (docs/formats.md).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rfidslam/experiments/tag_slam_pipeline.hpp"

namespace rfidslam::experiments {

/// The metrics.json object of a tag SLAM result.
nlohmann::ordered_json tag_slam_metrics(const TagSlamPipelineResult& result,
                                        const TagSlamPipelineConfig& config);

/// Writes every output file into out_dir (created if needed; each file atomically).
/// Returns the names of the picture files written, relative to out_dir.
std::vector<std::string> write_tag_slam_outputs(const std::filesystem::path& out_dir,
                                                const TagSlamPipelineResult& result,
                                                const TagSlamPipelineConfig& config);

}  // namespace rfidslam::experiments
