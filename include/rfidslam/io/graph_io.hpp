// Reading and writing pose graphs: g2o (VERTEX_SE2, VERTEX_XY, EDGE_SE2, EDGE_SE2_XY, FIX),
// TORO (VERTEX2, EDGE2) and, for reading, GTSAM's text format (ODOMETRY, LANDMARK).
#pragma once

#include <filesystem>
#include <string>

#include "rfidslam/graph/pose_graph.hpp"

namespace rfidslam::io {

enum class GraphFormat { kG2o, kToro, kGtsam };

/// Guesses the format from the extension and the first record; throws IoError if unknown.
GraphFormat detect_graph_format(const std::filesystem::path& path);

/// Reads a graph in any supported format. Throws IoError("file:line: field: what").
/// Vertices without a FIX line are free; the caller chooses the gauge.
graph::PoseGraph read_graph(const std::filesystem::path& path);
graph::PoseGraph read_graph(const std::filesystem::path& path, GraphFormat format);

/// Writes a graph at full precision (17 significant digits), atomically.
void write_graph(const std::filesystem::path& path, const graph::PoseGraph& graph,
                 GraphFormat format = GraphFormat::kG2o);

}  // namespace rfidslam::io
