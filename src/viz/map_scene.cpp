#include "rfidslam/viz/map_scene.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <string>

namespace rfidslam::viz {
namespace {

using world::Material;

// ROS map_server shows unknown cells as 205 grey.
constexpr Rgb8 kUnknownGrey{205, 205, 205};
constexpr Rgb8 kSlipTint{240, 215, 110};

struct MaterialStyle {
  Material material;
  const char* name;
  Rgb8 color;
};

constexpr std::array<MaterialStyle, 6> kMaterialStyles{{
    {Material::kFree, "free", {255, 255, 255}},
    {Material::kWall, "wall", {40, 40, 40}},
    {Material::kGlass, "glass", {90, 170, 230}},
    {Material::kObstacle, "obstacle", {190, 110, 40}},
    {Material::kShelf, "shelf", {130, 90, 160}},
    {Material::kUnknown, "unknown", kUnknownGrey},
}};

const MaterialStyle& style_of(Material m) {
  for (const MaterialStyle& s : kMaterialStyles) {
    if (s.material == m) return s;
  }
  return kMaterialStyles.back();
}

Rgb8 occupancy_color(std::int8_t value) {
  if (value < 0) return kUnknownGrey;
  const int v = std::min<int>(value, 100);
  const auto grey = static_cast<std::uint8_t>(255 - (v * 255 + 50) / 100);
  return {grey, grey, grey};
}

bool slips(const world::World& w, const CellIndex& c) {
  if (w.slip.width() == 0) return false;
  const Vec2 p = w.materials.limits().center_of(c);
  const std::optional<std::uint8_t> s = w.slip.get(w.slip.limits().cell_of(p));
  return s && *s != 0;
}

void add_segment(Segments& layer, const Vec2& a, const Vec2& b) {
  layer.segments.emplace_back(a, b);
}

template <typename Layer>
void push_if_used(std::vector<Layer>& layers, Layer layer) {
  const bool used = [&] {
    if constexpr (requires { layer.segments; })
      return !layer.segments.empty();
    else
      return !layer.points.empty();
  }();
  if (used) layers.push_back(std::move(layer));
}

}  // namespace

Background occupancy_background(const GridMap<std::int8_t>& occupancy) {
  Background out{GridMap<Rgb8>(occupancy.limits(), Rgb8{}), {}};
  bool seen_unknown = false;
  for (std::size_t i = 0; i < occupancy.data().size(); ++i) {
    out.cells.data()[i] = occupancy_color(occupancy.data()[i]);
    seen_unknown = seen_unknown || occupancy.data()[i] < 0;
  }
  out.legend.push_back({"occupied", to_color(occupancy_color(100))});
  if (seen_unknown) out.legend.push_back({"unknown", to_color(kUnknownGrey)});
  return out;
}

Background world_background(const world::World& world) {
  const GridMap<Material>& m = world.materials;
  Background out{GridMap<Rgb8>(m.limits(), Rgb8{}), {}};
  std::array<bool, kMaterialStyles.size()> used{};
  bool any_slip = false;
  for (std::size_t i = 0; i < m.data().size(); ++i) {
    const Material material = m.data()[i];
    const bool slip = material == Material::kFree && slips(world, m.limits().unlinear(i));
    out.cells.data()[i] = slip ? kSlipTint : style_of(material).color;
    any_slip = any_slip || slip;
    used[static_cast<std::size_t>(&style_of(material) - kMaterialStyles.data())] = true;
  }
  for (std::size_t k = 1; k < kMaterialStyles.size(); ++k) {  // free needs no legend
    if (used[k])
      out.legend.push_back({kMaterialStyles[k].name, to_color(kMaterialStyles[k].color)});
  }
  if (any_slip) out.legend.push_back({"loose ground (slip)", to_color(kSlipTint)});
  return out;
}

Polyline trajectory_polyline(const std::string& name,
                             const std::vector<StampedPose>& poses,
                             const Color& color) {
  Polyline line{name, {}, color};
  line.points.reserve(poses.size());
  for (const StampedPose& p : poses) line.points.push_back(p.pose.translation());
  return line;
}

void add_world(MapScene& scene, const world::World& world) {
  scene.background = world_background(world);
  PointSet uhf{"UHF tags", {}, rgb(0, 150, 136), Marker::kSquare, 6.0};
  for (const world::UhfTag& t : world.uhf_tags) uhf.points.push_back({t.position, {}, ""});
  PointSet hf{"HF tags", {}, rgb(255, 160, 0), Marker::kCircle, 6.0};
  for (const world::HfTag& t : world.hf_tags) hf.points.push_back({t.position, {}, ""});
  PointSet victims{"victims", {}, rgb(220, 20, 60), Marker::kCross, 12.0};
  for (const world::Victim& v : world.victims) {
    victims.points.push_back({v.position, {}, "V" + std::to_string(v.id)});
  }
  push_if_used(scene.points, std::move(uhf));
  push_if_used(scene.points, std::move(hf));
  push_if_used(scene.points, std::move(victims));
}

void add_start_points(MapScene& scene, const std::vector<Pose2>& starts) {
  PointSet set{"start", {}, rgb(0, 100, 0), Marker::kTriangle, 12.0};
  for (std::size_t i = 0; i < starts.size(); ++i) {
    set.points.push_back({starts[i].translation(), {}, "R" + std::to_string(i)});
  }
  push_if_used(scene.points, std::move(set));
}

void add_graph(MapScene& scene, const graph::PoseGraph& graph, const GraphStyle& style) {
  const auto position = [&graph](VertexId id) -> Vec2 {
    const graph::VertexRef ref = *graph.find(id);
    return ref.kind == graph::VertexRef::Kind::kPose ? graph.poses()[ref.index].pose.translation()
                                                     : graph.points()[ref.index].position;
  };
  Segments odometry{style.prefix + " odometry edges", {}, rgb(110, 110, 110, 0.8), 1.0};
  Segments loops{style.prefix + " loop closures", {}, rgb(214, 39, 40, 0.8), 1.0};
  Segments tag_edges{style.prefix + " tag edges", {}, rgb(255, 127, 14, 0.6), 0.8};
  for (const graph::PoseEdge& e : graph.pose_edges()) {
    const bool consecutive = e.to.value - e.from.value == 1 || e.from.value - e.to.value == 1;
    add_segment(consecutive ? odometry : loops, position(e.from), position(e.to));
  }
  for (const graph::PosePointEdge& e : graph.pose_point_edges()) {
    add_segment(tag_edges, position(e.pose), position(e.point));
  }
  for (const graph::PointEdge& e : graph.point_edges()) {
    add_segment(tag_edges, position(e.from), position(e.to));
  }
  push_if_used(scene.edges, std::move(odometry));
  push_if_used(scene.edges, std::move(loops));
  push_if_used(scene.edges, std::move(tag_edges));

  if (style.poses_as_trajectory && !graph.poses().empty()) {
    std::vector<graph::PoseVertex> poses = graph.poses();
    std::sort(poses.begin(), poses.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
    Polyline path{style.prefix + " poses", {}, palette_color(scene.trajectories.size()), 1.5};
    for (const graph::PoseVertex& v : poses) path.points.push_back(v.pose.translation());
    scene.trajectories.push_back(std::move(path));
  }
  const std::map<VertexId, Cov2> covariances(style.point_covariances.begin(),
                                             style.point_covariances.end());
  PointSet points{style.prefix + " points", {}, rgb(0, 150, 136), Marker::kCircle, 6.0};
  for (const graph::PointVertex& v : graph.points()) {
    const auto cov = covariances.find(v.id);
    points.points.push_back({v.position,
                             cov == covariances.end() ? std::nullopt : std::optional(cov->second),
                             std::to_string(v.id.value)});
  }
  push_if_used(scene.points, std::move(points));
}

}  // namespace rfidslam::viz
