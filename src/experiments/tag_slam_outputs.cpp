#include "rfidslam/experiments/tag_slam_outputs.hpp"

#include <sstream>

#include "rfidslam/io/atomic_file.hpp"
#include "rfidslam/io/graph_io.hpp"
#include "rfidslam/io/map_io.hpp"
#include "rfidslam/io/tum_io.hpp"
#include "rfidslam/viz/map_render.hpp"
#include "rfidslam/viz/map_scene.hpp"

namespace rfidslam::experiments {
namespace {
namespace fs = std::filesystem;
using nlohmann::ordered_json;

ordered_json stats_json(const eval::ErrorStats& s) {
  return {{"mean", s.mean}, {"std", s.std},   {"median", s.median},
          {"max", s.max},   {"rmse", s.rmse}, {"count", s.count}};
}

ordered_json errors_json(const std::optional<TrajectoryErrors>& e) {
  if (!e) return nullptr;
  return {{"position_m", stats_json(e->position_m)},
          {"heading_deg", stats_json(e->heading_deg)},
          {"final_position_m", e->final_position_m}};
}

ordered_json tag_errors_json(const std::optional<TagErrors>& e) {
  if (!e) return nullptr;
  return {{"position_m", stats_json(e->position_m)}, {"tags_matched", e->tags_matched}};
}

std::string tags_csv(const std::vector<tags::TagEstimate>& tags) {
  std::ostringstream out;
  out.precision(17);
  out << "tag,x,y,cov_xx,cov_xy,cov_yy,passages\n";
  for (const tags::TagEstimate& t : tags) {
    out << t.tag.value << "," << t.position.x() << "," << t.position.y() << "," << t.cov(0, 0)
        << "," << t.cov(0, 1) << "," << t.cov(1, 1) << "," << t.passages << "\n";
  }
  return out.str();
}

std::string routes_csv(const std::vector<VictimRoute>& routes) {
  std::ostringstream out;
  out.precision(6);
  out << "victim,step,tag,x,y,heading_deg,distance_m\n";
  for (const VictimRoute& r : routes) {
    for (std::size_t i = 0; i < r.route.steps.size(); ++i) {
      const tags::RouteStep& s = r.route.steps[i];
      out << r.victim << "," << i << "," << s.tag.value << "," << s.position.x() << ","
          << s.position.y() << "," << s.heading_deg << "," << s.distance_m << "\n";
    }
  }
  return out.str();
}

viz::PointSet tag_points(const std::string& name,
                         const std::vector<tags::TagEstimate>& tags,
                         const viz::Color& color,
                         bool ellipses) {
  viz::PointSet set{name, {}, color, viz::Marker::kCircle, 6.0, 2.0};
  for (const tags::TagEstimate& t : tags) {
    set.points.push_back({t.position, ellipses ? std::optional<Cov2>(t.cov) : std::nullopt, ""});
  }
  return set;
}

// A picture of the map with odometry, tracked and corrected trajectories and the tags.
void draw(const fs::path& path,
          const std::string& title,
          const TagSlamPipelineResult& r,
          bool corrected) {
  viz::MapScene scene;
  scene.title = title;
  if (r.map) scene.background = viz::occupancy_background(r.map->grid.to_ros());
  for (std::size_t i = 0; i < r.robots.size(); ++i) {
    const RobotOutcome& robot = r.robots[i];
    const Trajectory& t = corrected ? robot.corrected : robot.tracked;
    scene.trajectories.push_back(viz::trajectory_polyline(
        robot.name + (corrected ? " corrected" : " tracked"), t, viz::palette_color(i)));
  }
  scene.points.push_back(
      corrected ? tag_points("tags (optimised, 2 sigma)", r.team.group_tags.front(),
                             viz::rgb(200, 30, 30), true)
                : tag_points("tags (first reading)", r.tags_before, viz::rgb(200, 30, 30), false));
  viz::render_map(scene, path);
}

}  // namespace

ordered_json tag_slam_metrics(const TagSlamPipelineResult& r, const TagSlamPipelineConfig& c) {
  ordered_json robots = ordered_json::array();
  for (const RobotOutcome& robot : r.robots) {
    robots.push_back({{"name", robot.name},
                      {"poses", robot.tracked.size()},
                      {"tag_passages", robot.track.tag_passages.size()},
                      {"slip_intervals", robot.track.slips.size()},
                      {"odometry", errors_json(robot.odometry_errors)},
                      {"tracked", errors_json(robot.tracked_errors)},
                      {"corrected", errors_json(robot.corrected_errors)}});
  }
  ordered_json groups = ordered_json::array();
  for (std::size_t g = 0; g < r.team.groups.size(); ++g) {
    const tags::SolveSummary& s = r.team.group_solve[g];
    groups.push_back({{"robots", r.team.groups[g]},
                      {"tags", r.team.group_tags[g].size()},
                      {"solved", s.solved},
                      {"iterations", s.iterations},
                      {"initial_chi2", s.initial_chi2},
                      {"final_chi2", s.final_chi2},
                      {"message", s.message}});
    if (c.slam.laser_loops.enabled && g < r.team.group_laser_loops.size()) {
      const tags::LaserLoopSummary& l = r.team.group_laser_loops[g];
      groups.back()["laser_loops"] = {{"candidates", l.candidates}, {"low_score", l.low_score},
                                      {"gated", l.gated},           {"accepted", l.accepted},
                                      {"dropped", l.dropped}};
    }
  }
  return {{"command", "slam tags"},
          {"variant", c.slam.variant == tags::Variant::kLinear ? "linear" : "nonlinear"},
          {"scan_matching", c.tracker.use_scan_matching},
          {"robots", robots},
          {"groups", groups},
          {"tag_errors_before", tag_errors_json(r.tag_errors_before)},
          {"tag_errors_after", tag_errors_json(r.tag_errors_after)},
          {"routes", r.routes.size()},
          {"notes", r.team.notes},
          {"seconds",
           {{"tracking", r.tracking_seconds}, {"slam", r.slam_seconds}, {"map", r.map_seconds}}}};
}

std::vector<std::string> write_tag_slam_outputs(const fs::path& out,
                                                const TagSlamPipelineResult& r,
                                                const TagSlamPipelineConfig& config) {
  fs::create_directories(out);
  for (const RobotOutcome& robot : r.robots) {
    io::write_tum(out / (robot.name + "_tracked.tum"), robot.tracked);
    io::write_tum(out / (robot.name + "_corrected.tum"), robot.corrected);
    io::write_tum(out / (robot.name + "_odometry.tum"), robot.odometry);
  }
  io::write_file_atomic(out / "tags.csv", tags_csv(r.team.group_tags.front()));
  io::write_file_atomic(out / "routes.csv", routes_csv(r.routes));
  io::write_graph(out / "tag_graph.g2o", r.team.group_graphs.front().graph);
  std::vector<std::string> pictures;
  if (r.map) io::write_map(out / "map.yaml", r.map->grid.to_ros());
  draw(out / "before.png", "Tracked (before tag SLAM)", r, false);
  draw(out / "after.png", "Corrected by tag SLAM", r, true);
  pictures = {"before.png", "after.png"};
  io::write_json(out / "metrics.json", tag_slam_metrics(r, config));
  return pictures;
}

}  // namespace rfidslam::experiments
