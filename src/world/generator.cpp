// Floor-plan generator. Along each axis the building is cut into bands:
//   outer wall | room band | wall | corridor | wall | block | wall | corridor | ... | room band |
//   outer wall
// The corridors of both axes form a grid of rings (every inner block is a loop). Outer bands hold
// one row of rooms facing the corridor; inner blocks hold two rows (back to back), one row, or a
// shelf hall. The building size is rescaled until the free area is within 1 % of the request.
#include "rfidslam/world/generator.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/core/random.hpp"
#include "rfidslam/world/queries.hpp"

namespace rfidslam::world {
namespace {

enum Zone : std::uint8_t { kZoneNone = 0, kZoneRoom = 1, kZoneCorridor = 2, kZoneHall = 3 };

/// Half-open cell interval [lo, hi).
struct Span {
  int lo = 0;
  int hi = 0;
  int size() const { return hi - lo; }
};
Span intersect(const Span& a, const Span& b) { return {std::max(a.lo, b.lo), std::min(a.hi, b.hi)}; }

/// Axis-aligned cell rectangle; span[0] along x, span[1] along y.
struct Rect {
  Span x, y;
  const Span& along(int axis) const { return axis == 0 ? x : y; }
  Span& along(int axis) { return axis == 0 ? x : y; }
};

/// The config in cells.
struct CellSizes {
  int wall, outer, corridor, depth, width_min, width_max, door, shelf, aisle, margin;
};

int to_cells(double m, double res) { return std::max(1, static_cast<int>(std::lround(m / res))); }

CellSizes cell_sizes(const FloorPlanConfig& c) {
  const double r = c.resolution_m;
  return {to_cells(c.wall_thickness_m, r),   to_cells(c.outer_wall_thickness_m, r),
          to_cells(c.corridor_width_m, r),   to_cells(c.room_depth_m, r),
          to_cells(c.room_width_min_m, r),   to_cells(c.room_width_max_m, r),
          to_cells(c.door_width_m, r),       to_cells(c.shelf_depth_m, r),
          to_cells(c.aisle_width_m, r),      to_cells(0.15, r)};
}

double uniform(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
bool chance(Rng& rng, double p) { return uniform(rng, 0.0, 1.0) < p; }
int uniform_int(Rng& rng, int lo, int hi) {  // inclusive
  return hi <= lo ? lo : std::uniform_int_distribution<int>(lo, hi)(rng);
}

/// Bands and corridors along one axis of the building.
struct AxisLayout {
  std::vector<Span> bands;      ///< n + 1 bands
  std::vector<Span> corridors;  ///< n corridors, corridors[i] between bands[i] and bands[i + 1]
  Span interior;                ///< inside the outer walls
  Span corridor_extent() const { return {corridors.front().lo, corridors.back().hi}; }
};

/// Band sizes for n corridors: outer bands weigh 1, inner blocks `inner` (two rows of rooms, or
/// a shelf hall).
std::vector<int> band_sizes(int available, int n, double inner, Rng& rng) {
  std::vector<double> weights(static_cast<std::size_t>(n) + 1);
  for (std::size_t i = 0; i < weights.size(); ++i) {
    const bool outer = i == 0 || i + 1 == weights.size();
    weights[i] = (outer ? 1.0 : inner) * uniform(rng, 0.8, 1.2);
  }
  double total = 0.0;
  for (const double w : weights) total += w;
  std::vector<int> sizes;
  int used = 0;
  for (std::size_t i = 0; i + 1 < weights.size(); ++i) {
    sizes.push_back(static_cast<int>(available * weights[i] / total));
    used += sizes.back();
  }
  sizes.push_back(available - used);
  return sizes;
}

AxisLayout layout_axis(int length, const CellSizes& s, double inner, Rng& rng) {
  int n = std::max(2, static_cast<int>(std::lround(double(length) / (s.corridor + 2 * s.depth))));
  for (;; --n) {
    std::vector<int> corridor(static_cast<std::size_t>(n));
    int available = length - 2 * s.outer - 2 * n * s.wall;
    for (int& c : corridor) {
      c = std::max(s.door, static_cast<int>(std::lround(s.corridor * uniform(rng, 0.9, 1.1))));
      available -= c;
    }
    const std::vector<int> bands = band_sizes(available, n, inner, rng);
    const int smallest = *std::min_element(bands.begin(), bands.end());
    if (n > 2 && smallest < s.depth / 2) continue;
    AxisLayout axis;
    axis.interior = {s.outer, length - s.outer};
    int pos = s.outer;
    for (int i = 0; i <= n; ++i) {
      axis.bands.push_back({pos, pos + std::max(1, bands[static_cast<std::size_t>(i)])});
      pos = axis.bands.back().hi;
      if (i == n) break;
      pos += s.wall;
      axis.corridors.push_back({pos, pos + corridor[static_cast<std::size_t>(i)]});
      pos = axis.corridors.back().hi + s.wall;
    }
    return axis;
  }
}

/// A row of rooms: its rect, the axis it runs along, and the corridor sides it faces.
struct FacingSide {
  int axis;        ///< axis perpendicular to the wall (0: wall is at an x boundary)
  bool high;       ///< wall at the rect's high end along `axis`
  Span extent;     ///< where a corridor lies behind the wall, along the other axis
};
struct Row {
  Rect rect;
  int along;  ///< axis the rooms are lined up on
  std::vector<FacingSide> sides;
  bool outer;  ///< a row of an outer band (candidate store room)
};

/// Builds the grids while the layout is drawn.
class Canvas {
 public:
  Canvas(int width, int height, double res, const CellSizes& sizes)
      : sizes_(sizes),
        limits_(res, Vec2::Zero(), width, height),
        materials_(limits_, Material::kWall),
        zones_(limits_, kZoneNone) {}

  void fill(const Rect& r, Material m, Zone zone) {
    for (int y = std::max(0, r.y.lo); y < std::min(limits_.height(), r.y.hi); ++y) {
      for (int x = std::max(0, r.x.lo); x < std::min(limits_.width(), r.x.hi); ++x) {
        materials_.at({x, y}) = m;
        zones_.at({x, y}) = zone;
      }
    }
  }
  /// The wall strip of thickness `wall` beside rect r on the given side, over `span`.
  Rect wall_strip(const Rect& r, const FacingSide& side, const Span& span) const {
    Rect strip = r;
    const Span across = r.along(side.axis);
    strip.along(side.axis) = side.high ? Span{across.hi, across.hi + sizes_.wall}
                                       : Span{across.lo - sizes_.wall, across.lo};
    strip.along(1 - side.axis) = span;
    return strip;
  }
  const CellSizes& sizes() const { return sizes_; }
  GridMap<Material>& materials() { return materials_; }
  GridMap<std::uint8_t>& zones() { return zones_; }

 private:
  CellSizes sizes_;
  MapLimits limits_;
  GridMap<Material> materials_;
  GridMap<std::uint8_t> zones_;
};

/// Cuts a span into room spans of width in [min, max] separated by walls.
std::vector<Span> split_span(const Span& span, const CellSizes& s, Rng& rng) {
  std::vector<Span> rooms;
  int pos = span.lo;
  while (span.hi - pos > s.width_max + s.wall + s.width_min) {
    const int w = uniform_int(rng, s.width_min, s.width_max);
    rooms.push_back({pos, pos + w});
    pos += w + s.wall;
  }
  rooms.push_back({pos, span.hi});
  return rooms;
}

/// A door-sized span inside `room` (less margins), or size 0 when it does not fit.
Span door_span(const Span& room, int door, int margin, Rng& rng) {
  const int lo = room.lo + margin;
  const int hi = room.hi - margin - door;
  if (hi < lo) return {0, 0};
  const int start = uniform_int(rng, lo, hi);
  return {start, start + door};
}

/// Turns a room of an outer band into a store room: shelf rows at right angles to its corridor
/// wall, with aisles between them, along the side walls and in front (and behind when the room
/// is deep enough, so that a robot can circle each shelf).
void add_store_shelves(Canvas& canvas, const Rect& room, const Row& row) {
  const CellSizes& s = canvas.sizes();
  const FacingSide& front = row.sides.front();
  const Span depth = room.along(front.axis);
  const Span length = room.along(row.along);
  const int min_shelf = s.door;  // shorter shelves are not worth an aisle
  const bool back_aisle = depth.size() >= 2 * s.aisle + 2 * min_shelf;
  const int shelf_length = depth.size() - s.aisle - (back_aisle ? s.aisle : 0);
  const int rows = (length.size() - s.aisle) / (s.shelf + s.aisle);
  if (shelf_length < min_shelf || rows < 1) return;
  canvas.fill(room, Material::kFree, kZoneHall);  // tags along store-room shelves come first
  const int back = back_aisle ? s.aisle : 0;
  Rect shelf = room;
  shelf.along(front.axis) = front.high ? Span{depth.lo + back, depth.lo + back + shelf_length}
                                       : Span{depth.hi - back - shelf_length, depth.hi - back};
  const double gap = double(length.size() - rows * s.shelf) / (rows + 1);
  for (int k = 0; k < rows; ++k) {
    const int lo = length.lo + static_cast<int>(std::lround(gap * (k + 1) + k * s.shelf));
    shelf.along(row.along) = {lo, lo + s.shelf};
    canvas.fill(shelf, Material::kShelf, kZoneHall);
  }
}

/// Carves the rooms of one row with their corridor doors, glass walls and inner doors.
void carve_row(Canvas& canvas, const Row& row, const FloorPlanConfig& config, Rng& rng) {
  const CellSizes& s = canvas.sizes();
  const int across = 1 - row.along;
  const std::vector<Span> rooms = split_span(row.rect.along(row.along), s, rng);
  std::vector<bool> has_door(rooms.size(), false);
  for (std::size_t k = 0; k < rooms.size(); ++k) {
    Rect room = row.rect;
    room.along(row.along) = rooms[k];
    canvas.fill(room, Material::kFree, kZoneRoom);
    const bool store = config.shelves && row.outer && chance(rng, config.store_room_share);
    bool first = true;
    for (const FacingSide& side : row.sides) {
      const Span open = intersect(rooms[k], side.extent);
      if (open.size() <= 0) continue;
      if (chance(rng, config.glass_share)) canvas.fill(canvas.wall_strip(room, side, open), Material::kGlass, kZoneNone);
      const Span door = door_span(open, s.door, s.margin, rng);
      if (door.size() == 0 || (!first && !chance(rng, config.inner_door_share))) continue;
      canvas.fill(canvas.wall_strip(room, side, door), Material::kFree, kZoneNone);
      has_door[k] = true;
      first = false;
    }
    if (store) add_store_shelves(canvas, room, row);
  }
  // Doors between neighbours: always for a room without a corridor door (towards the middle of
  // the row, where the corridor is), otherwise by chance (loops through rooms).
  for (std::size_t k = 0; k + 1 < rooms.size(); ++k) {
    const bool forced = (!has_door[k] && k < rooms.size() / 2) ||
                        (!has_door[k + 1] && k + 1 >= rooms.size() / 2);
    if (!forced && !chance(rng, config.inner_door_share)) continue;
    Rect gap = row.rect;
    gap.along(row.along) = {rooms[k].hi, rooms[k + 1].lo};
    const Span door = door_span(row.rect.along(across), s.door, s.margin, rng);
    if (door.size() == 0) continue;
    gap.along(across) = door;
    canvas.fill(gap, Material::kFree, kZoneNone);
  }
}

/// A shelf hall filling an inner block: shelf rows along the long axis with aisles between,
/// cross aisles at both ends, and openings to the four surrounding corridors.
void carve_hall(Canvas& canvas, const Rect& block, const FloorPlanConfig& config) {
  const CellSizes& s = canvas.sizes();
  canvas.fill(block, Material::kFree, kZoneHall);
  const int along = block.x.size() >= block.y.size() ? 0 : 1;
  const int across = 1 - along;
  const int end_aisle = std::max(s.aisle, s.door + 2 * s.margin);
  const Span length = block.along(along);
  const Span width = block.along(across);
  // Openings: near both ends of each long side, in the middle of each short side.
  const int door = std::max(s.door, s.aisle);
  for (const bool high : {false, true}) {
    for (const int lo : {length.lo + s.margin, length.hi - s.margin - door}) {
      canvas.fill(canvas.wall_strip(block, {across, high, {}}, {lo, lo + door}), Material::kFree,
                  kZoneNone);
    }
    const int mid = (width.lo + width.hi - door) / 2;
    canvas.fill(canvas.wall_strip(block, {along, high, {}}, {mid, mid + door}), Material::kFree,
                kZoneNone);
  }
  const int shelf_length = length.size() - 2 * end_aisle;
  const int rows = (width.size() - s.aisle) / (s.shelf + s.aisle);
  if (shelf_length < s.width_min || rows < 1) return;
  const double gap = double(width.size() - rows * s.shelf) / (rows + 1);
  // Long rows get a cross aisle every ~8 m.
  const int pieces = std::max(1, static_cast<int>(std::lround(shelf_length * config.resolution_m / 8.0)));
  for (int k = 0; k < rows; ++k) {
    const int lo = width.lo + static_cast<int>(std::lround(gap * (k + 1) + k * s.shelf));
    for (int p = 0; p < pieces; ++p) {
      Rect shelf;
      shelf.along(across) = {lo, lo + s.shelf};
      const int a = length.lo + end_aisle + shelf_length * p / pieces;
      const int b = length.lo + end_aisle + shelf_length * (p + 1) / pieces;
      shelf.along(along) = {a + (p > 0 ? s.aisle / 2 : 0), b - (p + 1 < pieces ? s.aisle / 2 : 0)};
      canvas.fill(shelf, Material::kShelf, kZoneHall);
    }
  }
}

/// The rows of the outer bands and the inner blocks (rows or halls) of a layout.
void carve_layout(Canvas& canvas, const AxisLayout& ax, const AxisLayout& ay,
                  const FloorPlanConfig& config, Rng& rng) {
  const CellSizes& s = canvas.sizes();
  const Span cx = ax.corridor_extent();
  const Span cy = ay.corridor_extent();
  for (const Span& c : ax.corridors) canvas.fill({c, cy}, Material::kFree, kZoneCorridor);
  for (const Span& c : ay.corridors) canvas.fill({cx, c}, Material::kFree, kZoneCorridor);
  std::vector<Row> rows = {
      {{ax.interior, ay.bands.front()}, 0, {{1, true, cx}}, true},
      {{ax.interior, ay.bands.back()}, 0, {{1, false, cx}}, true},
      {{ax.bands.front(), cy}, 1, {{0, true, cy}}, true},
      {{ax.bands.back(), cy}, 1, {{0, false, cy}}, true}};
  std::vector<Rect> blocks;
  for (std::size_t j = 1; j + 1 < ay.bands.size(); ++j) {
    for (std::size_t i = 1; i + 1 < ax.bands.size(); ++i) blocks.push_back({ax.bands[i], ay.bands[j]});
  }
  std::vector<bool> hall(blocks.size(), false);
  if (config.shelves) {
    for (std::size_t b = 0; b < blocks.size(); ++b) hall[b] = chance(rng, config.shelf_hall_share);
    if (std::find(hall.begin(), hall.end(), true) == hall.end()) {
      hall[static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(blocks.size()) - 1))] = true;
    }
  }
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const Rect& block = blocks[b];
    if (hall[b]) {
      carve_hall(canvas, block, config);
      continue;
    }
    const int along = block.x.size() >= block.y.size() ? 0 : 1;
    const int across = 1 - along;
    const Span full = block.along(along);
    const Span depth = block.along(across);
    if (depth.size() >= 2 * (s.depth / 2) + s.wall) {  // two rows back to back
      const int split = depth.lo + static_cast<int>((depth.size() - s.wall) * uniform(rng, 0.4, 0.6));
      Rect low = block, high = block;
      low.along(across) = {depth.lo, split};
      high.along(across) = {split + s.wall, depth.hi};
      rows.push_back({low, along, {{across, false, full}}, false});
      rows.push_back({high, along, {{across, true, full}}, false});
    } else {
      const bool up = chance(rng, 0.5);
      rows.push_back({block, along, {{across, up, full}, {across, !up, full}}, false});
    }
  }
  for (const Row& row : rows) carve_row(canvas, row, config, rng);
}

/// One layout (no placements) for a building of width x height cells.
Canvas draw_layout(int width, int height, const FloorPlanConfig& config) {
  Rng rng = make_rng(config.seed, "floorplan.layout");
  const CellSizes sizes = cell_sizes(config);
  Canvas canvas(width, height, config.resolution_m, sizes);
  // Shelf halls get wider blocks so that they hold several shelf rows.
  const double inner = config.shelves ? 3.0 : 2.0;
  const AxisLayout ax = layout_axis(width, sizes, inner, rng);
  const AxisLayout ay = layout_axis(height, sizes, inner, rng);
  carve_layout(canvas, ax, ay, config, rng);
  return canvas;
}

double free_m2(Canvas& canvas, double res) {
  const auto& cells = canvas.materials().data();
  return double(std::count(cells.begin(), cells.end(), Material::kFree)) * res * res;
}

/// Rescales the building until the layout's free area is within 1 % of the request (keeping the
/// best of a few tries): each try scales the building area by requested / measured free area.
/// Placements later remove well under 1 % (obstacles only).
Canvas fit_layout(const FloorPlanConfig& config) {
  const double res = config.resolution_m;
  double building_m2 = config.free_area_m2 / 0.8;  // first guess: 80 % of the building is free
  double best_error = 1e300;
  Canvas best(1, 1, res, cell_sizes(config));
  for (int attempt = 0; attempt < 8 && best_error >= 0.01; ++attempt) {
    const double w_m = std::sqrt(building_m2 * config.aspect_ratio);
    const int w = static_cast<int>(std::lround(w_m / res));
    const int h = static_cast<int>(std::lround(building_m2 / w_m / res));
    Canvas canvas = draw_layout(w, h, config);
    const double area = free_m2(canvas, res);
    const double error = std::abs(area / config.free_area_m2 - 1.0);
    if (error < best_error) {
      best_error = error;
      best = std::move(canvas);
    }
    building_m2 *= config.free_area_m2 / std::max(area, 1.0);
  }
  return best;
}

}  // namespace

void FloorPlanConfig::validate() const {
  std::string bad;
  auto check = [&bad](bool ok, const char* what) {
    if (!ok) bad += std::string(" ") + what;
  };
  check(free_area_m2 >= 80.0 && free_area_m2 <= 100000.0, "free_area_m2 (in [80, 100000])");
  check(resolution_m >= 0.01 && resolution_m <= 0.2, "resolution_m (in [0.01, 0.2])");
  check(aspect_ratio >= 0.25 && aspect_ratio <= 4.0, "aspect_ratio (in [0.25, 4])");
  check(corridor_width_m >= 0.8 && corridor_width_m <= 10.0, "corridor_width_m (in [0.8, 10])");
  check(room_depth_m >= 2.0 && room_depth_m <= 20.0, "room_depth_m (in [2, 20])");
  check(room_width_min_m >= 1.5 && room_width_min_m <= 20.0, "room_width_min_m (in [1.5, 20])");
  check(room_width_max_m >= room_width_min_m && room_width_max_m <= 40.0,
        "room_width_max_m (in [room_width_min_m, 40])");
  check(wall_thickness_m > 0.0 && wall_thickness_m <= 1.0, "wall_thickness_m (in (0, 1])");
  check(outer_wall_thickness_m > 0.0 && outer_wall_thickness_m <= 2.0,
        "outer_wall_thickness_m (in (0, 2])");
  check(door_width_m >= 0.6 && door_width_m <= room_width_min_m - 0.4,
        "door_width_m (in [0.6, room_width_min_m - 0.4])");
  for (const auto& [value, name] :
       {std::pair{inner_door_share, "inner_door_share"}, {glass_share, "glass_share"},
        {shelf_hall_share, "shelf_hall_share"}, {store_room_share, "store_room_share"}}) {
    check(value >= 0.0 && value <= 1.0, (std::string(name) + " (in [0, 1])").c_str());
  }
  check(shelf_depth_m >= 0.2 && shelf_depth_m <= 3.0, "shelf_depth_m (in [0.2, 3])");
  check(aisle_width_m >= 0.8 && aisle_width_m <= 10.0, "aisle_width_m (in [0.8, 10])");
  if (!bad.empty()) throw ConfigError("floor plan config: bad" + bad);
  placement.validate();
}

World generate_floor_plan(const FloorPlanConfig& config) {
  config.validate();
  Canvas canvas = fit_layout(config);
  World world;
  world.name = "floorplan-" + std::to_string(static_cast<long long>(std::lround(config.free_area_m2))) +
               (config.shelves ? "-shelves" : "") + "-seed" + std::to_string(config.seed);
  world.materials = canvas.materials();
  world.slip = GridMap<std::uint8_t>(world.materials.limits(), 0);
  // Tags along corridors and shelves first (Vorst), victims inside rooms first.
  GridMap<std::uint8_t> tag_zones(world.materials.limits(), 0);
  GridMap<std::uint8_t> victim_zones(world.materials.limits(), 0);
  for (std::size_t i = 0; i < tag_zones.data().size(); ++i) {
    const std::uint8_t zone = canvas.zones().data()[i];
    tag_zones.data()[i] = zone == kZoneCorridor || zone == kZoneHall;
    victim_zones.data()[i] = zone == kZoneRoom;
  }
  populate_world(world, config.placement, config.seed, &tag_zones, &victim_zones);
  return world;
}

}  // namespace rfidslam::world
