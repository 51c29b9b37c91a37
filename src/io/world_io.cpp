// World folder reader and writer. Materials go through the ROS map writer in raw mode (cell
// value = Material code), so they read back exactly; the trinary map.yaml beside it is for ROS
// tools only. Slip zones are stored as rectangles (row runs merged downwards).
#include "rfidslam/io/world_io.hpp"

#include <algorithm>
#include <array>
#include <type_traits>
#include <string>
#include <vector>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/atomic_file.hpp"
#include "rfidslam/io/map_io.hpp"
#include "rfidslam/io/text_reader.hpp"
#include "rfidslam/io/yaml_fields.hpp"

namespace rfidslam::io {
namespace {

namespace fs = std::filesystem;
using world::Material;

constexpr const char* kFormat = "rfidslam-world";
constexpr std::int64_t kVersion = 1;
constexpr const char* kUhfHeader = "id,x_m,y_m,facing_rad";
constexpr const char* kPointHeader = "id,x_m,y_m";
constexpr const char* kSlipHeader = "x_min_m,y_min_m,x_max_m,y_max_m";

fs::path world_yaml_of(const fs::path& path) {
  return fs::is_directory(path) ? path / "world.yaml" : path;
}

/// ROS occupancy for other tools: blocking materials occupied, glass too (robots cannot pass).
GridMap<std::int8_t> occupancy_of(const world::World& w) {
  GridMap<std::int8_t> grid(w.materials.limits(), -1);
  for (std::size_t i = 0; i < grid.data().size(); ++i) {
    const Material m = w.materials.data()[i];
    grid.data()[i] = m == Material::kFree ? 0 : m == Material::kUnknown ? -1 : 100;
  }
  return grid;
}

GridMap<std::int8_t> codes_of(const GridMap<Material>& materials) {
  GridMap<std::int8_t> grid(materials.limits(), 0);
  for (std::size_t i = 0; i < grid.data().size(); ++i) {
    grid.data()[i] = static_cast<std::int8_t>(materials.data()[i]);
  }
  return grid;
}

/// Slip cells as rectangles [x0, x1) x [y0, y1) in cells: runs along rows, merged with the
/// identical run of the row above.
std::vector<std::array<int, 4>> slip_rectangles(const GridMap<std::uint8_t>& slip) {
  std::vector<std::array<int, 4>> done, open;  // open: rectangles ending at the current row
  for (int y = 0; y < slip.height(); ++y) {
    std::vector<std::array<int, 4>> next;
    for (int x = 0; x < slip.width();) {
      if (!slip.at({x, y})) {
        ++x;
        continue;
      }
      const int x0 = x;
      while (x < slip.width() && slip.at({x, y})) ++x;
      auto it = std::find_if(open.begin(), open.end(),
                             [&](const auto& r) { return r[0] == x0 && r[1] == x; });
      if (it != open.end()) {
        next.push_back({x0, x, (*it)[2], y + 1});
        open.erase(it);
      } else {
        next.push_back({x0, x, y, y + 1});
      }
    }
    done.insert(done.end(), open.begin(), open.end());
    open = std::move(next);
  }
  done.insert(done.end(), open.begin(), open.end());
  return done;
}

std::string slip_csv(const world::World& w) {
  const MapLimits& L = w.materials.limits();
  std::string out = std::string(kSlipHeader) + "\n";
  for (const auto& r : slip_rectangles(w.slip)) {
    const Vec2 lo = L.origin_m() + L.resolution_m() * Vec2(r[0], r[2]);
    const Vec2 hi = L.origin_m() + L.resolution_m() * Vec2(r[1], r[3]);
    out += format_real(lo.x()) + "," + format_real(lo.y()) + "," + format_real(hi.x()) + "," +
           format_real(hi.y()) + "\n";
  }
  return out;
}

std::string uhf_csv(const world::World& w) {
  std::string out = std::string(kUhfHeader) + "\n";
  for (const world::UhfTag& t : w.uhf_tags) {
    out += std::to_string(t.id.value) + "," + format_real(t.position.x()) + "," +
           format_real(t.position.y()) + "," + format_real(t.facing_rad) + "\n";
  }
  return out;
}

template <typename Item>
std::string points_csv(const std::vector<Item>& items) {
  std::string out = std::string(kPointHeader) + "\n";
  for (const Item& item : items) {
    std::uint64_t id = 0;
    if constexpr (std::is_same_v<Item, world::Victim>) {
      id = item.id;
    } else {
      id = item.id.value;
    }
    out += std::to_string(id) + "," + format_real(item.position.x()) + "," +
           format_real(item.position.y()) + "\n";
  }
  return out;
}

std::string world_yaml(const world::World& w) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << kFormat;
  out << YAML::Key << "version" << YAML::Value << kVersion;
  out << YAML::Key << "name" << YAML::Value << YAML::DoubleQuoted << w.name;
  for (const auto& [key, file] :
       {std::pair{"map", "map.yaml"}, {"materials", "materials.yaml"},
        {"slip_zones", "slip_zones.csv"}, {"uhf_tags", "uhf_tags.csv"},
        {"hf_tags", "hf_tags.csv"}, {"victims", "victims.csv"}}) {
    out << YAML::Key << key << YAML::Value << file;
  }
  out << YAML::EndMap;
  return std::string("# rfidslam world (docs/formats.md, \"World files\")\n") + out.c_str() +
         "\n";
}

/// Reads a CSV with the given header; calls row(tokens) for every data line.
template <typename Row>
void read_csv(const fs::path& path, const char* header, Row&& row) {
  const std::string text = read_text_file(path);
  const std::string source = path.string();
  LineReader lines(text, source);
  std::string_view line;
  if (!lines.next(line) || line != header) {
    throw IoError(source, 1, "header", std::string("expected \"") + header + "\"");
  }
  while (lines.next(line)) {
    if (is_blank_or_comment(line)) continue;
    std::string spaced(line);
    std::replace(spaced.begin(), spaced.end(), ',', ' ');
    Tokens tokens(spaced, source, lines.line_number());
    row(tokens);
    tokens.finish();
  }
}

void read_slip(const fs::path& path, world::World& w) {
  const MapLimits& L = w.materials.limits();
  w.slip = GridMap<std::uint8_t>(L, 0);
  read_csv(path, kSlipHeader, [&](Tokens& t) {
    // One value per statement: argument evaluation order is unspecified.
    const double x_min = t.real("x_min_m");
    const double y_min = t.real("y_min_m");
    const double x_max = t.real("x_max_m");
    const double y_max = t.real("y_max_m");
    const Vec2 lo(x_min, y_min);
    const Vec2 hi(x_max, y_max);
    if (!(hi.x() > lo.x() && hi.y() > lo.y())) t.fail("x_max_m", "rectangle is empty");
    // Cells whose centres lie inside the rectangle.
    const CellIndex a = L.cell_of(lo + Vec2::Constant(0.5 * L.resolution_m()));
    const CellIndex b = L.cell_of(hi - Vec2::Constant(0.5 * L.resolution_m()));
    for (int y = std::max(0, a.y); y <= std::min(L.height() - 1, b.y); ++y) {
      for (int x = std::max(0, a.x); x <= std::min(L.width() - 1, b.x); ++x) w.slip.at({x, y}) = 1;
    }
  });
}

GridMap<Material> read_materials(const fs::path& yaml) {
  const RosMap map = read_map(yaml);
  if (map.metadata.mode != MapMode::kRaw) {
    throw IoError(yaml.string(), 0, "mode", "materials map must be raw");
  }
  GridMap<Material> materials(map.grid.limits(), Material::kUnknown);
  for (std::size_t i = 0; i < materials.data().size(); ++i) {
    const std::int8_t v = map.grid.data()[i];
    if (v < 0 || v > static_cast<std::int8_t>(Material::kUnknown)) {
      const CellIndex c = map.grid.limits().unlinear(i);
      throw IoError(yaml.string(), 0, "materials",
                    "cell (" + std::to_string(c.x) + ", " + std::to_string(c.y) +
                        ") has no material code: " + std::to_string(v));
    }
    materials.data()[i] = static_cast<Material>(v);
  }
  return materials;
}

}  // namespace

bool is_world_file(const fs::path& path) {
  const fs::path yaml = world_yaml_of(path);
  if (!fs::is_regular_file(yaml)) return false;
  const YAML::Node node = load_yaml_file(yaml);
  return node.IsMap() && node["format"] && node["format"].IsScalar() &&
         node["format"].as<std::string>() == kFormat;
}

void write_world(const fs::path& dir, const world::World& w) {
  if (w.slip.data().size() != w.materials.data().size()) {
    throw std::invalid_argument("write_world: slip grid must have the materials' size");
  }
  AtomicDirectory out(dir);
  write_map(out.path() / "map.yaml", occupancy_of(w), MapMode::kTrinary);
  write_map(out.path() / "materials.yaml", codes_of(w.materials), MapMode::kRaw);
  write_file_atomic(out.path() / "slip_zones.csv", slip_csv(w));
  write_file_atomic(out.path() / "uhf_tags.csv", uhf_csv(w));
  write_file_atomic(out.path() / "hf_tags.csv", points_csv(w.hf_tags));
  write_file_atomic(out.path() / "victims.csv", points_csv(w.victims));
  write_file_atomic(out.path() / "world.yaml", world_yaml(w));
  out.commit();
}

world::World read_world(const fs::path& path) {
  const fs::path yaml = world_yaml_of(path);
  const fs::path dir = yaml.parent_path();
  YamlFields fields(load_yaml_file(yaml), yaml.string());
  std::string format, name, map = "map.yaml", materials = "materials.yaml";
  std::string slip = "slip_zones.csv", uhf = "uhf_tags.csv", hf = "hf_tags.csv";
  std::string victims = "victims.csv";
  std::int64_t version = 0;
  fields.require("format", format);
  fields.require("version", version);
  fields.get("name", name);
  fields.get("map", map);
  fields.get("materials", materials);
  fields.get("slip_zones", slip);
  fields.get("uhf_tags", uhf);
  fields.get("hf_tags", hf);
  fields.get("victims", victims);
  fields.finish();
  if (format != kFormat) throw ConfigError(yaml.string() + ": format: expected " + kFormat);
  if (version != kVersion) {
    throw ConfigError(yaml.string() + ": version: unsupported " + std::to_string(version));
  }
  world::World w;
  w.name = name;
  w.materials = read_materials(dir / materials);
  read_slip(dir / slip, w);
  read_csv(dir / uhf, kUhfHeader, [&](Tokens& t) {
    const TagId id{t.natural("id")};
    const double x = t.real("x_m");
    const double y = t.real("y_m");
    w.uhf_tags.push_back({id, Vec2(x, y), t.real("facing_rad")});
  });
  read_csv(dir / hf, kPointHeader, [&](Tokens& t) {
    const TagId id{t.natural("id")};
    const double x = t.real("x_m");
    w.hf_tags.push_back({id, Vec2(x, t.real("y_m"))});
  });
  read_csv(dir / victims, kPointHeader, [&](Tokens& t) {
    const std::uint64_t id = t.natural("id");
    if (id > UINT32_MAX) t.fail("id", "too large");
    const double x = t.real("x_m");
    w.victims.push_back({static_cast<std::uint32_t>(id), Vec2(x, t.real("y_m"))});
  });
  return w;
}

world::World world_from_map_file(const fs::path& map_yaml, const world::FromMapOptions& options) {
  const RosMap map = read_map(map_yaml);
  world::World w = world::world_from_occupancy(map.grid, options);
  w.name = fs::absolute(map_yaml).parent_path().filename().string();
  return w;
}

world::World load_world(const fs::path& path, const world::FromMapOptions& options) {
  if (is_world_file(path)) return read_world(path);
  return world_from_map_file(path, options);
}

}  // namespace rfidslam::io
