#include "rfidslam/io/file_info.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/graph_io.hpp"
#include "rfidslam/io/map_io.hpp"
#include "rfidslam/io/run_io.hpp"
#include "rfidslam/io/text_reader.hpp"
#include "rfidslam/io/tum_io.hpp"

namespace rfidslam::io {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
namespace {

/// Union-find over vertex indices (poses first, then points).
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  std::size_t find(std::size_t i) {
    while (parent_[i] != i) {
      parent_[i] = parent_[parent_[i]];  // path halving
      i = parent_[i];
    }
    return i;
  }
  void join(std::size_t a, std::size_t b) { parent_[find(a)] = find(b); }

 private:
  std::vector<std::size_t> parent_;
};

std::size_t vertex_index(const graph::PoseGraph& g, VertexId id) {
  const graph::VertexRef ref = *g.find(id);
  return ref.kind == graph::VertexRef::Kind::kPose ? ref.index : g.poses().size() + ref.index;
}

/// Axis-aligned bounds of every vertex position; null when the graph is empty.
json bounds_of(const graph::PoseGraph& g) {
  if (g.vertex_count() == 0) return nullptr;
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity());
  Vec2 hi = -lo;
  const auto grow = [&](const Vec2& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const auto& v : g.poses()) grow(v.pose.translation());
  for (const auto& v : g.points()) grow(v.position);
  return json{{"min_x", lo.x()}, {"min_y", lo.y()}, {"max_x", hi.x()}, {"max_y", hi.y()}};
}

std::size_t count_fixed(const graph::PoseGraph& g) {
  std::size_t n = 0;
  for (const auto& v : g.poses()) n += v.fixed ? 1 : 0;
  for (const auto& v : g.points()) n += v.fixed ? 1 : 0;
  return n;
}

bool first_record_is_number(const fs::path& path) {
  const std::optional<std::string> word = first_record_word(path);
  return word && parse_real(*word).has_value();
}

const char* kind_name(FileKind kind) {
  switch (kind) {
    case FileKind::kGraph: return "graph";
    case FileKind::kMap: return "map";
    case FileKind::kRun: return "run";
    case FileKind::kTrajectory: break;
  }
  return "trajectory";
}

const char* format_name(GraphFormat f) {
  switch (f) {
    case GraphFormat::kG2o: return "g2o";
    case GraphFormat::kToro: return "toro";
    case GraphFormat::kGtsam: break;
  }
  return "gtsam";
}

}  // namespace

std::size_t count_components(const graph::PoseGraph& g) {
  DisjointSets sets(g.vertex_count());
  for (const auto& e : g.pose_edges()) sets.join(vertex_index(g, e.from), vertex_index(g, e.to));
  for (const auto& e : g.pose_point_edges()) {
    sets.join(vertex_index(g, e.pose), vertex_index(g, e.point));
  }
  for (const auto& e : g.point_edges()) sets.join(vertex_index(g, e.from), vertex_index(g, e.to));
  std::size_t roots = 0;
  for (std::size_t i = 0; i < g.vertex_count(); ++i) roots += sets.find(i) == i ? 1 : 0;
  return roots;
}

json describe_graph(const graph::PoseGraph& g) {
  const std::size_t components = count_components(g);
  return json{{"vertices", {{"VERTEX_SE2", g.poses().size()}, {"VERTEX_XY", g.points().size()}}},
              {"edges",
               {{"EDGE_SE2", g.pose_edges().size()},
                {"EDGE_SE2_XY", g.pose_point_edges().size()},
                {"EDGE_XY_XY", g.point_edges().size()}}},
              {"fixed", count_fixed(g)},
              {"bounds_m", bounds_of(g)},
              {"components", components},
              {"connected", components == 1}};
}

json describe_map(const GridMap<std::int8_t>& grid) {
  std::size_t free = 0, occupied = 0, unknown = 0, partial = 0;
  for (const std::int8_t v : grid.data()) {
    if (v < 0) {
      ++unknown;
    } else if (v == 0) {
      ++free;
    } else if (v == 100) {
      ++occupied;
    } else {
      ++partial;
    }
  }
  const MapLimits& l = grid.limits();
  const double cell_m2 = l.resolution_m() * l.resolution_m();
  const auto area = [&](std::size_t n) { return static_cast<double>(n) * cell_m2; };
  return json{{"width_cells", l.width()},
              {"height_cells", l.height()},
              {"resolution_m", l.resolution_m()},
              {"origin_m", {l.origin_m().x(), l.origin_m().y()}},
              {"size_m", {l.width_m(), l.height_m()}},
              {"cells", {{"free", free}, {"occupied", occupied}, {"unknown", unknown},
                         {"partial", partial}}},
              {"area_m2", {{"free", area(free)}, {"occupied", area(occupied)},
                           {"unknown", area(unknown)}, {"partial", area(partial)}}}};
}

json describe_run(const Run& run) {
  json streams = json::object();
  for (const RunStream s : kRunStreams) {
    json entry{{"count", run_stream_size(run, s)}};
    double first = 0.0, last = 0.0;
    if (run_stream_span(run, s, first, last)) {
      entry["t_first_s"] = first;
      entry["t_last_s"] = last;
      entry["span_s"] = last - first;
    }
    streams[std::string(run_stream_file(s))] = entry;
  }
  return json{{"producer", run.info.producer}, {"version", run.info.version},
              {"seed", run.info.seed},         {"world", run.info.world},
              {"robot", run.info.robot.value}, {"streams", streams}};
}

json describe_trajectory(const std::vector<StampedPose>& poses) {
  double length = 0.0;
  for (std::size_t i = 1; i < poses.size(); ++i) {
    length += (poses[i].pose.translation() - poses[i - 1].pose.translation()).norm();
  }
  json out{{"poses", poses.size()}, {"length_m", length}};
  if (!poses.empty()) {
    out["t_first_s"] = poses.front().t_s;
    out["t_last_s"] = poses.back().t_s;
    out["span_s"] = poses.back().t_s - poses.front().t_s;
  }
  return out;
}

FileKind detect_file_kind(const fs::path& path) {
  if (fs::is_directory(path)) {
    if (fs::exists(path / "run.yaml")) return FileKind::kRun;
    throw IoError(path.string(), 0, "", "folder without run.yaml is not a run folder");
  }
  if (!fs::exists(path)) throw IoError(path.string(), 0, "", "no such file");
  const std::string ext = path.extension().string();
  if (ext == ".yaml" || ext == ".yml") return FileKind::kMap;
  if (ext == ".tum") return FileKind::kTrajectory;
  if (ext == ".txt") return first_record_is_number(path) ? FileKind::kTrajectory : FileKind::kGraph;
  if (graph_format_from_extension(path)) return FileKind::kGraph;
  throw IoError(path.string(), 0, "",
                "unknown file kind (expected .g2o, .graph, .txt, .tum, a map .yaml or a run "
                "folder)");
}

json describe_file(const fs::path& path) {
  const FileKind kind = detect_file_kind(path);
  json out{{"file", path.string()}, {"kind", kind_name(kind)}};
  switch (kind) {
    case FileKind::kGraph: {
      const GraphFormat format = detect_graph_format(path);
      out["format"] = format_name(format);
      out.update(describe_graph(read_graph(path, format)));
      break;
    }
    case FileKind::kMap: {
      const RosMap map = read_map(path);
      out["image"] = map.metadata.image.string();
      out.update(describe_map(map.grid));
      break;
    }
    case FileKind::kRun: out.update(describe_run(read_run(path))); break;
    case FileKind::kTrajectory: out.update(describe_trajectory(read_tum(path))); break;
  }
  return out;
}

}  // namespace rfidslam::io
