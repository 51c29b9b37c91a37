#include "rfidslam/io/graph_io.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <map>
#include <set>
#include <unordered_map>
#include <utility>
#include <vector>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/atomic_file.hpp"
#include "rfidslam/io/text_reader.hpp"

namespace rfidslam::io {
namespace {

using graph::PointEdge;
using graph::PointVertex;
using graph::PoseEdge;
using graph::PoseGraph;
using graph::PosePointEdge;
using graph::PoseVertex;
using graph::VertexRef;

/// A parsed record with the line it came from, for errors found after parsing.
template <typename T>
struct Located {
  T value;
  std::size_t line = 0;
};

/// Everything a file holds, before it is checked against itself and built into a graph.
struct GraphRecords {
  std::vector<Located<PoseVertex>> poses;
  std::vector<Located<PointVertex>> points;
  std::vector<Located<PoseEdge>> pose_edges;
  std::vector<Located<PosePointEdge>> pose_point_edges;
  std::vector<Located<PointEdge>> point_edges;
  std::vector<Located<VertexId>> fixed;
};

// ---- numbers and matrices -------------------------------------------------------------------

VertexId read_id(Tokens& t, std::string_view field) { return VertexId{t.integer(field)}; }

Pose2 read_pose(Tokens& t, std::string_view x, std::string_view y, std::string_view yaw) {
  const double px = t.real(x);
  const double py = t.real(y);
  return {px, py, t.real(yaw)};
}

Vec2 read_vec2(Tokens& t, std::string_view x, std::string_view y) {
  const double px = t.real(x);
  return {px, t.real(y)};
}

template <typename Matrix>
void require_positive_definite(const Tokens& t, const Matrix& m, std::string_view field) {
  const Eigen::LLT<Matrix> llt(m);
  if (llt.info() != Eigen::Success) t.fail(field, "matrix is not positive definite");
}

/// Symmetric 3x3 from its upper triangle in g2o order I11 I12 I13 I22 I23 I33.
Info3 read_upper3(Tokens& t, std::string_view field) {
  double v[6];
  for (double& x : v) x = t.real(field);
  Info3 m;
  m << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
  require_positive_definite(t, m, field);
  return m;
}

/// Symmetric 2x2 from I11 I12 I22.
Info2 read_upper2(Tokens& t, std::string_view field) {
  double v[3];
  for (double& x : v) x = t.real(field);
  Info2 m;
  m << v[0], v[1], v[1], v[2];
  require_positive_definite(t, m, field);
  return m;
}

/// TORO's order: I11 I12 I22 I33 I13 I23.
Info3 read_toro_info(Tokens& t) {
  double v[6];
  for (double& x : v) x = t.real("information");
  Info3 m;
  m << v[0], v[1], v[4], v[1], v[2], v[5], v[4], v[5], v[3];
  require_positive_definite(t, m, "information");
  return m;
}

template <typename Matrix>
Matrix covariance_to_information(const Tokens& t, const Matrix& covariance) {
  require_positive_definite(t, covariance, "covariance");
  Matrix info = covariance.llt().solve(Matrix::Identity());
  return 0.5 * (info + info.transpose());
}

void require_distinct(const Tokens& t, VertexId a, VertexId b) {
  if (a == b) t.fail("to", "edge joins vertex " + std::to_string(a.value) + " to itself");
}

// ---- record parsers, one per format --------------------------------------------------------

PoseEdge read_pose_edge(Tokens& t) {
  PoseEdge e;
  e.from = read_id(t, "from");
  e.to = read_id(t, "to");
  require_distinct(t, e.from, e.to);
  e.measurement = read_pose(t, "dx", "dy", "dyaw");
  return e;
}

template <typename Edge>
Edge read_point_edge(Tokens& t, const char* from, const char* to) {
  Edge e;
  const VertexId a = read_id(t, from);
  const VertexId b = read_id(t, to);
  require_distinct(t, a, b);
  e.measurement = read_vec2(t, "dx", "dy");
  e.information = read_upper2(t, "information");
  if constexpr (std::is_same_v<Edge, PosePointEdge>) {
    e.pose = a;
    e.point = b;
  } else {
    e.from = a;
    e.to = b;
  }
  return e;
}

void parse_g2o_record(Tokens& t, std::string_view tag, GraphRecords& r) {
  const std::size_t line = t.line_number();
  if (tag == "VERTEX_SE2") {
    const VertexId id = read_id(t, "id");
    r.poses.push_back({{id, read_pose(t, "x", "y", "yaw")}, line});
  } else if (tag == "VERTEX_XY") {
    const VertexId id = read_id(t, "id");
    r.points.push_back({{id, read_vec2(t, "x", "y")}, line});
  } else if (tag == "EDGE_SE2") {
    PoseEdge e = read_pose_edge(t);
    e.information = read_upper3(t, "information");
    r.pose_edges.push_back({e, line});
  } else if (tag == "EDGE_SE2_XY") {
    r.pose_point_edges.push_back({read_point_edge<PosePointEdge>(t, "pose", "point"), line});
  } else if (tag == "EDGE_XY_XY") {
    r.point_edges.push_back({read_point_edge<PointEdge>(t, "from", "to"), line});
  } else if (tag == "FIX") {
    r.fixed.push_back({read_id(t, "id"), line});
    while (!t.done()) r.fixed.push_back({read_id(t, "id"), line});
  } else {
    t.fail("record", "unsupported g2o record type '" + std::string(tag) + "'");
  }
}

void parse_toro_record(Tokens& t, std::string_view tag, GraphRecords& r) {
  const std::size_t line = t.line_number();
  if (tag == "VERTEX2" || tag == "VERTEX") {
    const VertexId id = read_id(t, "id");
    r.poses.push_back({{id, read_pose(t, "x", "y", "yaw")}, line});
  } else if (tag == "EDGE2" || tag == "EDGE") {
    PoseEdge e = read_pose_edge(t);
    e.information = read_toro_info(t);
    r.pose_edges.push_back({e, line});
  } else {
    t.fail("record", "unsupported TORO record type '" + std::string(tag) + "'");
  }
}

void parse_gtsam_record(Tokens& t, std::string_view tag, GraphRecords& r) {
  const std::size_t line = t.line_number();
  if (tag == "ODOMETRY") {
    PoseEdge e = read_pose_edge(t);
    double v[6];  // xx xy xt yy yt tt
    for (double& x : v) x = t.real("covariance");
    Cov3 c;
    c << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
    e.information = covariance_to_information(t, c);
    r.pose_edges.push_back({e, line});
  } else if (tag == "LANDMARK") {
    PosePointEdge e;
    e.pose = read_id(t, "pose");
    e.point = read_id(t, "landmark");
    require_distinct(t, e.pose, e.point);
    e.measurement = read_vec2(t, "x", "y");
    double v[3];  // xx xy yy
    for (double& x : v) x = t.real("covariance");
    Cov2 c;
    c << v[0], v[1], v[1], v[2];
    e.information = covariance_to_information(t, c);
    r.pose_point_edges.push_back({e, line});
  } else {
    t.fail("record", "unsupported GTSAM record type '" + std::string(tag) + "'");
  }
}

GraphRecords parse_records(std::string_view text, GraphFormat format, const std::string& source) {
  GraphRecords records;
  LineReader lines(text, source);
  std::string_view line;
  while (lines.next(line)) {
    if (is_blank_or_comment(line)) continue;
    Tokens t(line, source, lines.line_number());
    const std::string_view tag = t.word("record");
    switch (format) {
      case GraphFormat::kG2o: parse_g2o_record(t, tag, records); break;
      case GraphFormat::kToro: parse_toro_record(t, tag, records); break;
      case GraphFormat::kGtsam: parse_gtsam_record(t, tag, records); break;
    }
    t.finish();
  }
  return records;
}

// ---- initial values for files without vertices ----------------------------------------------

/// The first edge joining a to b in either direction, as the pose of b in a's frame.
std::optional<Pose2> odometry_between(const std::map<std::pair<std::int64_t, std::int64_t>,
                                                     Pose2>& first_edge,
                                      std::int64_t a, std::int64_t b) {
  if (const auto it = first_edge.find({a, b}); it != first_edge.end()) return it->second;
  if (const auto it = first_edge.find({b, a}); it != first_edge.end()) {
    return it->second.inverse();
  }
  return std::nullopt;
}

/// Poses by composing odometry along the sorted ids (first id at the origin).
void compose_odometry(GraphRecords& r, const std::string& source) {
  std::set<std::int64_t> ids;
  std::map<std::pair<std::int64_t, std::int64_t>, Pose2> first_edge;
  for (const auto& [e, line] : r.pose_edges) {
    ids.insert(e.from.value);
    ids.insert(e.to.value);
    first_edge.try_emplace({e.from.value, e.to.value}, e.measurement);
  }
  Pose2 pose;
  std::optional<std::int64_t> previous;
  for (const std::int64_t id : ids) {
    if (previous) {
      const auto step = odometry_between(first_edge, *previous, id);
      if (!step) {
        throw IoError(source, 0, "vertices",
                      "file has no vertices, and no edge joins consecutive poses " +
                          std::to_string(*previous) + " and " + std::to_string(id) +
                          ", so their initial values cannot be composed from odometry");
      }
      pose = pose * *step;
    }
    r.poses.push_back({{VertexId{id}, pose}, 0});
    previous = id;
  }
}

/// Points at their first observation, seen from the (already initialised) pose.
void place_points_at_first_observation(GraphRecords& r) {
  std::unordered_map<VertexId, Pose2> poses;
  for (const auto& [v, line] : r.poses) poses.emplace(v.id, v.pose);
  std::set<std::int64_t> placed;
  for (const auto& [e, line] : r.pose_point_edges) {
    const auto pose = poses.find(e.pose);
    if (pose == poses.end() || !placed.insert(e.point.value).second) continue;
    r.points.push_back({{e.point, pose->second * e.measurement}, line});
  }
}

void initialise_missing_vertices(GraphRecords& r, const std::string& source) {
  if (!r.poses.empty() || !r.points.empty()) return;
  compose_odometry(r, source);
  place_points_at_first_observation(r);
}

// ---- building the graph, checking ids ------------------------------------------------------

std::string id_text(VertexId id) { return std::to_string(id.value); }

void add_vertices(PoseGraph& g, const GraphRecords& r, const std::string& source) {
  const auto add = [&](const auto& v, std::size_t line, auto&& insert) {
    if (const auto ref = g.find(v.id)) {
      throw IoError(source, line, "id", "duplicate vertex id " + id_text(v.id));
    }
    insert(v);
  };
  for (const auto& [v, line] : r.poses) add(v, line, [&](const PoseVertex& p) { g.add_pose(p); });
  for (const auto& [v, line] : r.points) {
    add(v, line, [&](const PointVertex& p) { g.add_point(p); });
  }
}

void require_vertex(const PoseGraph& g, VertexId id, VertexRef::Kind kind, const std::string& source,
                    std::size_t line, const char* field) {
  const auto ref = g.find(id);
  if (!ref) throw IoError(source, line, field, "unknown vertex id " + id_text(id));
  if (ref->kind != kind) {
    throw IoError(source, line, field,
                  "vertex " + id_text(id) + " is a " +
                      (ref->kind == VertexRef::Kind::kPose ? "pose" : "point") + ", expected a " +
                      (kind == VertexRef::Kind::kPose ? "pose" : "point"));
  }
}

void add_edges(PoseGraph& g, const GraphRecords& r, const std::string& source) {
  constexpr auto kPose = VertexRef::Kind::kPose;
  constexpr auto kPoint = VertexRef::Kind::kPoint;
  for (const auto& [e, line] : r.pose_edges) {
    require_vertex(g, e.from, kPose, source, line, "from");
    require_vertex(g, e.to, kPose, source, line, "to");
    g.add_edge(e);
  }
  for (const auto& [e, line] : r.pose_point_edges) {
    require_vertex(g, e.pose, kPose, source, line, "pose");
    require_vertex(g, e.point, kPoint, source, line, "point");
    g.add_edge(e);
  }
  for (const auto& [e, line] : r.point_edges) {
    require_vertex(g, e.from, kPoint, source, line, "from");
    require_vertex(g, e.to, kPoint, source, line, "to");
    g.add_edge(e);
  }
}

void apply_fixed(PoseGraph& g, const GraphRecords& r, const std::string& source) {
  for (const auto& [id, line] : r.fixed) {
    if (!g.find(id)) throw IoError(source, line, "id", "FIX names unknown vertex " + id_text(id));
    g.set_fixed(id);
  }
}

// ---- writing -------------------------------------------------------------------------------

/// Appends " v1 v2 ..." at full precision.
void append_values(std::string& out, std::initializer_list<double> values) {
  for (const double v : values) {
    out += ' ';
    append_real(out, v);
  }
}

void append_ids(std::string& out, const char* tag, VertexId a) {
  out += tag;
  out += ' ';
  out += id_text(a);
}

void append_ids(std::string& out, const char* tag, VertexId a, VertexId b) {
  append_ids(out, tag, a);
  out += ' ';
  out += id_text(b);
}

void append_upper2(std::string& out, const Info2& m) { append_values(out, {m(0, 0), m(0, 1), m(1, 1)}); }

void format_g2o_vertices(std::string& out, const PoseGraph& g) {
  for (const PoseVertex& v : g.poses()) {
    append_ids(out, "VERTEX_SE2", v.id);
    append_values(out, {v.pose.x(), v.pose.y(), v.pose.yaw()});
    out += '\n';
  }
  for (const PointVertex& v : g.points()) {
    append_ids(out, "VERTEX_XY", v.id);
    append_values(out, {v.position.x(), v.position.y()});
    out += '\n';
  }
}

void format_fixed(std::string& out, const PoseGraph& g) {
  std::string ids;
  for (const PoseVertex& v : g.poses()) {
    if (v.fixed) ids += ' ' + id_text(v.id);
  }
  for (const PointVertex& v : g.points()) {
    if (v.fixed) ids += ' ' + id_text(v.id);
  }
  if (!ids.empty()) out += "FIX" + ids + '\n';
}

void format_g2o_edges(std::string& out, const PoseGraph& g) {
  for (const PoseEdge& e : g.pose_edges()) {
    append_ids(out, "EDGE_SE2", e.from, e.to);
    const Info3& m = e.information;
    append_values(out, {e.measurement.x(), e.measurement.y(), e.measurement.yaw(), m(0, 0),
                        m(0, 1), m(0, 2), m(1, 1), m(1, 2), m(2, 2)});
    out += '\n';
  }
  for (const PosePointEdge& e : g.pose_point_edges()) {
    append_ids(out, "EDGE_SE2_XY", e.pose, e.point);
    append_values(out, {e.measurement.x(), e.measurement.y()});
    append_upper2(out, e.information);
    out += '\n';
  }
  for (const PointEdge& e : g.point_edges()) {
    append_ids(out, "EDGE_XY_XY", e.from, e.to);
    append_values(out, {e.measurement.x(), e.measurement.y()});
    append_upper2(out, e.information);
    out += '\n';
  }
}

std::string format_g2o(const PoseGraph& g) {
  std::string out;
  out.reserve(64 * g.vertex_count() + 160 * g.edge_count());
  format_g2o_vertices(out, g);
  format_fixed(out, g);
  format_g2o_edges(out, g);
  return out;
}

std::string format_toro(const PoseGraph& g) {
  if (!g.points().empty() || !g.pose_point_edges().empty() || !g.point_edges().empty()) {
    throw IoError("TORO format holds only poses and pose edges; this graph has points");
  }
  std::string out;
  for (const PoseVertex& v : g.poses()) {
    append_ids(out, "VERTEX2", v.id);
    append_values(out, {v.pose.x(), v.pose.y(), v.pose.yaw()});
    out += '\n';
  }
  for (const PoseEdge& e : g.pose_edges()) {
    append_ids(out, "EDGE2", e.from, e.to);
    const Info3& m = e.information;
    append_values(out, {e.measurement.x(), e.measurement.y(), e.measurement.yaw(), m(0, 0),
                        m(0, 1), m(1, 1), m(2, 2), m(0, 2), m(1, 2)});
    out += '\n';
  }
  return out;
}

std::optional<GraphFormat> format_from_first_record(const std::filesystem::path& path) {
  const std::optional<std::string> tag = first_record_word(path);
  if (!tag) return std::nullopt;
  if (tag->starts_with("VERTEX_") || tag->starts_with("EDGE_") || *tag == "FIX") {
    return GraphFormat::kG2o;
  }
  if (*tag == "VERTEX2" || *tag == "EDGE2") return GraphFormat::kToro;
  if (*tag == "ODOMETRY" || *tag == "LANDMARK") return GraphFormat::kGtsam;
  return std::nullopt;
}

}  // namespace

std::optional<GraphFormat> graph_format_from_extension(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".g2o") return GraphFormat::kG2o;
  if (ext == ".graph" || ext == ".toro") return GraphFormat::kToro;
  if (ext == ".txt") return GraphFormat::kGtsam;
  return std::nullopt;
}

GraphFormat detect_graph_format(const std::filesystem::path& path) {
  if (const auto format = graph_format_from_extension(path)) return *format;
  if (const auto format = format_from_first_record(path)) return *format;
  throw IoError(path.string(), 0, "",
                "unknown graph format (expected .g2o, .graph (TORO) or .txt (GTSAM))");
}

PoseGraph parse_graph(std::string_view text, GraphFormat format, const std::string& source) {
  GraphRecords records = parse_records(text, format, source);
  initialise_missing_vertices(records, source);
  PoseGraph graph;
  add_vertices(graph, records, source);
  add_edges(graph, records, source);
  apply_fixed(graph, records, source);
  return graph;
}

PoseGraph read_graph(const std::filesystem::path& path, GraphFormat format) {
  return parse_graph(read_text_file(path), format, path.string());
}

PoseGraph read_graph(const std::filesystem::path& path) {
  return read_graph(path, detect_graph_format(path));
}

std::string format_graph(const PoseGraph& graph, GraphFormat format) {
  switch (format) {
    case GraphFormat::kG2o: return format_g2o(graph);
    case GraphFormat::kToro: return format_toro(graph);
    case GraphFormat::kGtsam: break;
  }
  throw IoError("writing GTSAM's text format is not supported (read only); write .g2o instead");
}

void write_graph(const std::filesystem::path& path, const PoseGraph& graph, GraphFormat format) {
  std::string text;
  try {
    text = format_graph(graph, format);
  } catch (const IoError& e) {
    throw IoError(path.string(), 0, "", e.what());
  }
  write_file_atomic(path, text);
}

}  // namespace rfidslam::io
