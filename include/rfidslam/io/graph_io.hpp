// Reading and writing pose graphs: g2o (VERTEX_SE2, VERTEX_XY, EDGE_SE2, EDGE_SE2_XY, FIX),
// TORO (VERTEX2, EDGE2) and, for reading, GTSAM's text format (ODOMETRY, LANDMARK).
// docs/formats.md gives every record and the rules for files without vertices.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "rfidslam/graph/pose_graph.hpp"

namespace rfidslam::io {

enum class GraphFormat { kG2o, kToro, kGtsam };

/// Guesses the format from the extension and the first record; throws IoError if unknown.
GraphFormat detect_graph_format(const std::filesystem::path& path);

/// The format named by an extension (".g2o", ".graph" = TORO, ".txt" = GTSAM), if any.
std::optional<GraphFormat> graph_format_from_extension(const std::filesystem::path& path);

/// Reads a graph in any supported format. Throws IoError("file:line: field: what").
/// Vertices without a FIX line are free; the caller chooses the gauge.
/// A file without any vertex record (edges only, and every GTSAM file) gets its poses by
/// composing the edges i -> i+1 from the first id at the origin; see docs/formats.md.
graph::PoseGraph read_graph(const std::filesystem::path& path);
graph::PoseGraph read_graph(const std::filesystem::path& path, GraphFormat format);

/// Parses graph text; `source` names it in error messages.
graph::PoseGraph parse_graph(std::string_view text, GraphFormat format,
                             const std::string& source = "<text>");

/// Writes a graph at full precision (17 significant digits), atomically.
void write_graph(const std::filesystem::path& path, const graph::PoseGraph& graph,
                 GraphFormat format = GraphFormat::kG2o);

/// The graph as file text (what write_graph writes). Throws IoError for GTSAM (read only),
/// and for TORO when the graph holds points.
std::string format_graph(const graph::PoseGraph& graph, GraphFormat format);

}  // namespace rfidslam::io
