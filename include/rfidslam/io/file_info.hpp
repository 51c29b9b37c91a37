// What a file holds, as one JSON object: pose graphs (counts by record type, bounds,
// connectivity), maps (size, resolution, free/occupied/unknown cells and areas), run folders
// (streams with counts and time spans) and TUM trajectories (poses, span, path length).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "rfidslam/core/grid_map.hpp"
#include "rfidslam/core/run_data.hpp"
#include "rfidslam/graph/pose_graph.hpp"

namespace rfidslam::io {

/// The kinds of file describe_file understands.
enum class FileKind { kGraph, kMap, kRun, kTrajectory };

/// Decides the kind from the path: a folder with run.yaml is a run, .yaml a map, .tum a
/// trajectory, .g2o/.graph a graph, and .txt a TUM trajectory if its first record starts with
/// a number, else a GTSAM graph. Throws IoError for anything else.
FileKind detect_file_kind(const std::filesystem::path& path);

/// Reads the file and describes it ({"file", "kind", ...}; docs/formats.md, `rfidslam info`).
nlohmann::ordered_json describe_file(const std::filesystem::path& path);

nlohmann::ordered_json describe_graph(const graph::PoseGraph& graph);
nlohmann::ordered_json describe_map(const GridMap<std::int8_t>& grid);
nlohmann::ordered_json describe_run(const Run& run);
nlohmann::ordered_json describe_trajectory(const std::vector<StampedPose>& poses);

/// Number of connected components of the graph (vertices joined by any edge; 0 if empty).
std::size_t count_components(const graph::PoseGraph& graph);

}  // namespace rfidslam::io
