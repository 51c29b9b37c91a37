// ROS map_server maps: a YAML file (image, resolution, origin, negate, thresholds, mode) and
// its image (PGM P2/P5 with 8 or 16 bits, or PNG), read into GridMap<int8_t> with ROS
// OccupancyGrid values (-1 unknown, 0 free .. 100 occupied). Image row 0 is the top of the
// map; grid row 0 is the bottom. Writing produces YAML + 8-bit binary PGM.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "rfidslam/core/grid_map.hpp"
#include "rfidslam/core/pose2.hpp"

namespace rfidslam::io {

/// How image values become occupancy (map_server "mode").
enum class MapMode { kTrinary, kScale, kRaw };

/// The fields of a map_server YAML file.
struct MapMetadata {
  std::filesystem::path image;    ///< as written in the YAML (relative to the YAML's folder)
  double resolution_m = 0.05;     ///< cell size [m]
  Pose2 origin;                   ///< pose of the lower-left pixel [m, m, rad]
  bool negate = false;            ///< true: white is occupied, black free
  double occupied_thresh = 0.65;  ///< occupancy probability above which a cell is occupied
  double free_thresh = 0.196;     ///< occupancy probability below which a cell is free
  MapMode mode = MapMode::kTrinary;
};

/// A grey image, row 0 at the top; alpha is empty when the image has none.
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> gray;   ///< row-major, 0 = black, 255 = white
  std::vector<std::uint8_t> alpha;  ///< 0 = transparent, 255 = opaque
};

/// A map read from disk: its metadata and the grid. The grid's origin is (origin.x, origin.y);
/// a non-zero origin yaw is kept in metadata only (GridMap cells are axis-aligned).
struct RosMap {
  MapMetadata metadata;
  GridMap<std::int8_t> grid;
};

/// Reads a map_server YAML and its image. Throws IoError / ConfigError with file:line: key.
RosMap read_map(const std::filesystem::path& yaml_path);
/// Parses map_server YAML text. Unknown keys are errors (typos); negate may be 0/1 or a bool.
MapMetadata parse_map_yaml(const std::string& text, const std::string& source = "map.yaml");

/// Decodes a PGM (P2 or P5; maxval up to 65535, scaled to 0..255).
GrayImage parse_pgm(std::string_view bytes, const std::string& source = "<pgm>");
/// Reads a PGM or PNG image (by extension; PNG through Cairo).
GrayImage read_image(const std::filesystem::path& path);

/// map_server's rule for one pixel (see docs/formats.md).
std::int8_t occupancy_of_pixel(std::uint8_t gray, std::uint8_t alpha, const MapMetadata& m);
/// Turns an image into a grid by that rule, flipping rows so grid row 0 is the image bottom.
GridMap<std::int8_t> occupancy_from_image(const GrayImage& image, const MapMetadata& m);

/// Writes `<yaml_path>` and an 8-bit PGM beside it (same stem), each atomically.
/// kTrinary writes map_saver's colours (254 free for values <= 25, 0 occupied for >= 65,
/// 205 otherwise); kRaw writes the values themselves (255 for unknown) and reads back exactly.
/// kScale is not supported for writing (std::invalid_argument).
void write_map(const std::filesystem::path& yaml_path, const GridMap<std::int8_t>& grid,
               MapMode mode = MapMode::kTrinary);

/// The text of the YAML and of the PGM that write_map writes.
std::string format_map_yaml(const MapMetadata& m);
std::string format_pgm(const GrayImage& image);
/// The image write_map stores for a grid (row 0 at the top).
GrayImage image_from_occupancy(const GridMap<std::int8_t>& grid, MapMode mode);

}  // namespace rfidslam::io
