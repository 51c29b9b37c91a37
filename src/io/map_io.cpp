#include "rfidslam/io/map_io.hpp"

#include <cairo.h>

#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/atomic_file.hpp"
#include "rfidslam/io/text_reader.hpp"
#include "rfidslam/io/yaml_fields.hpp"

namespace rfidslam::io {
namespace fs = std::filesystem;
namespace {

// ---- YAML ------------------------------------------------------------------------------------

MapMode parse_mode(const std::string& text, const YamlFields& f, const YAML::Node& at) {
  if (text == "trinary") return MapMode::kTrinary;
  if (text == "scale") return MapMode::kScale;
  if (text == "raw") return MapMode::kRaw;
  f.fail(at, "mode", "expected trinary, scale or raw, got '" + text + "'");
}

bool parse_negate(const std::string& text, const YamlFields& f, const YAML::Node& at) {
  if (text == "0" || text == "false" || text == "False") return false;
  if (text == "1" || text == "true" || text == "True") return true;
  f.fail(at, "negate", "expected 0, 1, true or false, got '" + text + "'");
}

void check_metadata(const MapMetadata& m, const YamlFields& f, const YAML::Node& root) {
  if (!(m.resolution_m > 0.0)) f.fail(root["resolution"], "resolution", "must be positive");
  if (!(m.free_thresh >= 0.0 && m.free_thresh <= 1.0)) {
    f.fail(root["free_thresh"], "free_thresh", "must lie in [0, 1]");
  }
  if (!(m.occupied_thresh >= 0.0 && m.occupied_thresh <= 1.0)) {
    f.fail(root["occupied_thresh"], "occupied_thresh", "must lie in [0, 1]");
  }
  if (m.free_thresh > m.occupied_thresh) {
    f.fail(root["free_thresh"], "free_thresh", "must not exceed occupied_thresh");
  }
  if (m.image.empty()) f.fail(root["image"], "image", "must name the image file");
}

// ---- PGM -------------------------------------------------------------------------------------

/// Reads the netpbm header: magic, width, height, maxval; '#' comments anywhere in it.
class PgmHeader {
 public:
  PgmHeader(std::string_view bytes, const std::string& source) : bytes_(bytes), source_(source) {}

  std::string_view magic() {
    if (bytes_.size() < 2 || bytes_[0] != 'P' || (bytes_[1] != '2' && bytes_[1] != '5')) {
      fail("magic", "not a PGM file (expected P2 or P5)");
    }
    pos_ = 2;
    return bytes_.substr(0, 2);
  }

  /// The next decimal number in [1, max] (or [0, max] with allow_zero).
  std::uint64_t number(const char* field, std::uint64_t max, bool allow_zero = false) {
    skip_space_and_comments();
    std::uint64_t value = 0;
    std::size_t digits = 0;
    while (pos_ < bytes_.size() && bytes_[pos_] >= '0' && bytes_[pos_] <= '9') {
      value = value * 10 + static_cast<std::uint64_t>(bytes_[pos_] - '0');
      if (value > max) fail(field, "value is out of range (at most " + std::to_string(max) + ")");
      ++pos_;
      ++digits;
    }
    if (digits == 0) fail(field, pos_ >= bytes_.size() ? "file ends early" : "not a number");
    if (value == 0 && !allow_zero) fail(field, "must be positive");
    return value;
  }

  /// Position of the first data byte of P5: after exactly one whitespace byte.
  std::size_t end_of_header() {
    if (pos_ >= bytes_.size() || !is_space(bytes_[pos_])) fail("maxval", "no data after header");
    return pos_ + 1;
  }
  std::size_t pos() const { return pos_; }
  void skip_space_and_comments() {
    while (pos_ < bytes_.size()) {
      if (bytes_[pos_] == '#') {
        while (pos_ < bytes_.size() && bytes_[pos_] != '\n') ++pos_;
      } else if (is_space(bytes_[pos_])) {
        ++pos_;
      } else {
        break;
      }
    }
  }
  [[noreturn]] void fail(const char* field, const std::string& message) const {
    throw IoError(source_, 0, field, message);
  }

 private:
  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
  }
  std::string_view bytes_;
  std::size_t pos_ = 0;
  const std::string& source_;
};

constexpr std::uint64_t kMaxImageSide = 1u << 16;
constexpr std::uint64_t kMaxImagePixels = 1u << 28;

std::uint8_t to_byte(std::uint64_t value, std::uint64_t maxval) {
  if (maxval == 255) return static_cast<std::uint8_t>(value);
  return static_cast<std::uint8_t>(std::lround(255.0 * static_cast<double>(value) /
                                               static_cast<double>(maxval)));
}

void read_p5_pixels(std::string_view bytes, PgmHeader& h, std::uint64_t maxval, GrayImage& img) {
  const std::size_t begin = h.end_of_header();
  const std::size_t per_pixel = maxval > 255 ? 2 : 1;
  const std::size_t needed = img.gray.size() * per_pixel;
  if (bytes.size() - begin < needed) {
    h.fail("pixels", "image data ends early: expected " + std::to_string(needed) + " bytes, got " +
                         std::to_string(bytes.size() - begin));
  }
  for (std::size_t i = 0; i < img.gray.size(); ++i) {
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + begin + i * per_pixel);
    const std::uint64_t v = per_pixel == 2 ? (std::uint64_t{p[0]} << 8) | p[1] : p[0];
    if (v > maxval) h.fail("pixels", "pixel " + std::to_string(i) + " exceeds maxval");
    img.gray[i] = to_byte(v, maxval);
  }
}

void read_p2_pixels(PgmHeader& h, std::uint64_t maxval, GrayImage& img) {
  for (std::size_t i = 0; i < img.gray.size(); ++i) {
    const std::string field = "pixel " + std::to_string(i);
    img.gray[i] = to_byte(h.number(field.c_str(), maxval, true), maxval);
  }
}

// ---- PNG through Cairo ---------------------------------------------------------------------

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};

GrayImage read_png(const fs::path& path) {
  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface(
      cairo_image_surface_create_from_png(path.c_str()));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
    throw IoError(path.string(), 0, "", std::string("cannot read PNG: ") +
                                            cairo_status_to_string(cairo_surface_status(surface.get())));
  }
  const cairo_format_t format = cairo_image_surface_get_format(surface.get());
  if (format != CAIRO_FORMAT_RGB24 && format != CAIRO_FORMAT_ARGB32) {
    throw IoError(path.string(), 0, "", "unsupported PNG pixel format");
  }
  GrayImage img;
  img.width = cairo_image_surface_get_width(surface.get());
  img.height = cairo_image_surface_get_height(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  const std::size_t n = static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height);
  img.gray.resize(n);
  if (format == CAIRO_FORMAT_ARGB32) img.alpha.resize(n);
  for (int r = 0; r < img.height; ++r) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(r) * stride);
    for (int c = 0; c < img.width; ++c) {
      const std::uint32_t px = row[c];
      const std::uint32_t a = format == CAIRO_FORMAT_ARGB32 ? px >> 24 : 255u;
      std::uint32_t sum = ((px >> 16) & 0xff) + ((px >> 8) & 0xff) + (px & 0xff);
      // Cairo stores premultiplied colour; undo it so a half-transparent grey stays grey.
      if (a > 0 && a < 255) sum = std::min<std::uint32_t>(765, (sum * 255 + a / 2) / a);
      const std::size_t i = static_cast<std::size_t>(r) * static_cast<std::size_t>(img.width) +
                            static_cast<std::size_t>(c);
      img.gray[i] = static_cast<std::uint8_t>((sum + 1) / 3);
      if (!img.alpha.empty()) img.alpha[i] = static_cast<std::uint8_t>(a);
    }
  }
  return img;
}

std::string lowercase_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  return ext;
}

const char* mode_name(MapMode mode) {
  switch (mode) {
    case MapMode::kTrinary: return "trinary";
    case MapMode::kScale: return "scale";
    case MapMode::kRaw: break;
  }
  return "raw";
}

// map_saver's thresholds for trinary output [percent].
constexpr int kSaverFreeMax = 25;
constexpr int kSaverOccupiedMin = 65;

std::uint8_t trinary_pixel(std::int8_t value) {
  if (value < 0) return 205;
  if (value <= kSaverFreeMax) return 254;
  if (value >= kSaverOccupiedMin) return 0;
  return 205;
}

std::uint8_t raw_pixel(std::int8_t value) {
  return value < 0 || value > 100 ? 255 : static_cast<std::uint8_t>(value);
}

}  // namespace

MapMetadata parse_map_yaml(const std::string& text, const std::string& source) {
  const YAML::Node root = load_yaml_text(text, source);
  YamlFields f(root, source);
  MapMetadata m;
  std::string image;
  f.require("image", image);
  m.image = image;
  f.require("resolution", m.resolution_m);
  f.require("origin", m.origin);
  std::string negate = "0";
  f.get("negate", negate);
  m.negate = parse_negate(negate, f, root["negate"]);
  f.get("occupied_thresh", m.occupied_thresh);
  f.get("free_thresh", m.free_thresh);
  std::string mode = "trinary";
  f.get("mode", mode);
  m.mode = parse_mode(mode, f, root["mode"]);
  f.finish();
  check_metadata(m, f, root);
  return m;
}

GrayImage parse_pgm(std::string_view bytes, const std::string& source) {
  PgmHeader h(bytes, source);
  const bool ascii = h.magic() == "P2";
  GrayImage img;
  img.width = static_cast<int>(h.number("width", kMaxImageSide));
  img.height = static_cast<int>(h.number("height", kMaxImageSide));
  const std::uint64_t maxval = h.number("maxval", 65535);
  const std::uint64_t pixels = static_cast<std::uint64_t>(img.width) * static_cast<std::uint64_t>(img.height);
  // Every pixel takes at least one byte: refuse early rather than allocate for a lie.
  if (pixels > kMaxImagePixels || pixels > bytes.size()) {
    h.fail("pixels", "image data ends early: " + std::to_string(img.width) + "x" +
                         std::to_string(img.height) + " pixels in " + std::to_string(bytes.size()) +
                         " bytes");
  }
  img.gray.resize(pixels);
  if (ascii) {
    read_p2_pixels(h, maxval, img);
  } else {
    read_p5_pixels(bytes, h, maxval, img);
  }
  return img;
}

GrayImage read_image(const fs::path& path) {
  const std::string ext = lowercase_extension(path);
  if (ext == ".png") return read_png(path);
  if (ext == ".pgm") return parse_pgm(read_text_file(path), path.string());
  throw IoError(path.string(), 0, "image", "unsupported image type '" + ext + "' (PGM or PNG)");
}

std::int8_t occupancy_of_pixel(std::uint8_t gray, std::uint8_t alpha, const MapMetadata& m) {
  const int shade = m.negate ? 255 - gray : gray;
  if (m.mode == MapMode::kRaw) return shade <= 100 ? static_cast<std::int8_t>(shade) : -1;
  const double occ = (255.0 - shade) / 255.0;
  if (occ > m.occupied_thresh) return 100;
  if (occ < m.free_thresh) return 0;
  if (m.mode == MapMode::kTrinary || alpha == 0) return -1;
  const double ratio = (occ - m.free_thresh) / (m.occupied_thresh - m.free_thresh);
  return static_cast<std::int8_t>(1 + static_cast<int>(98.0 * ratio));
}

GridMap<std::int8_t> occupancy_from_image(const GrayImage& image, const MapMetadata& m) {
  const MapLimits limits(m.resolution_m, Vec2(m.origin.x(), m.origin.y()), image.width,
                         image.height);
  GridMap<std::int8_t> grid(limits, -1);
  // The rule depends only on (grey, transparent?): tabulate it once for the large maps.
  std::array<std::int8_t, 256> opaque{};
  std::array<std::int8_t, 256> transparent{};
  for (int v = 0; v < 256; ++v) {
    opaque[v] = occupancy_of_pixel(static_cast<std::uint8_t>(v), 255, m);
    transparent[v] = occupancy_of_pixel(static_cast<std::uint8_t>(v), 0, m);
  }
  const auto w = static_cast<std::size_t>(image.width);
  for (std::size_t r = 0; r < static_cast<std::size_t>(image.height); ++r) {
    const std::uint8_t* gray = image.gray.data() + r * w;
    const std::uint8_t* alpha = image.alpha.empty() ? nullptr : image.alpha.data() + r * w;
    std::int8_t* out = grid.data().data() + (static_cast<std::size_t>(image.height) - 1 - r) * w;
    for (std::size_t c = 0; c < w; ++c) {
      out[c] = alpha != nullptr && alpha[c] == 0 ? transparent[gray[c]] : opaque[gray[c]];
    }
  }
  return grid;
}

RosMap read_map(const fs::path& yaml_path) {
  RosMap map;
  map.metadata = parse_map_yaml(read_text_file(yaml_path), yaml_path.string());
  const fs::path image_path = map.metadata.image.is_absolute()
                                  ? map.metadata.image
                                  : yaml_path.parent_path() / map.metadata.image;
  if (!fs::exists(image_path)) {
    throw IoError(yaml_path.string(), 0, "image", "image file " + image_path.string() +
                                                      " does not exist");
  }
  map.grid = occupancy_from_image(read_image(image_path), map.metadata);
  return map;
}

GrayImage image_from_occupancy(const GridMap<std::int8_t>& grid, MapMode mode) {
  if (mode == MapMode::kScale) throw std::invalid_argument("write_map: scale mode is read-only");
  GrayImage img;
  img.width = grid.width();
  img.height = grid.height();
  img.gray.resize(grid.limits().cell_count());
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      const std::int8_t v = grid.at({x, y});
      const std::size_t i = static_cast<std::size_t>(grid.height() - 1 - y) *
                                static_cast<std::size_t>(grid.width()) +
                            static_cast<std::size_t>(x);
      img.gray[i] = mode == MapMode::kRaw ? raw_pixel(v) : trinary_pixel(v);
    }
  }
  return img;
}

std::string format_pgm(const GrayImage& image) {
  std::string out = "P5\n" + std::to_string(image.width) + " " + std::to_string(image.height) +
                    "\n255\n";
  out.append(reinterpret_cast<const char*>(image.gray.data()), image.gray.size());
  return out;
}

std::string format_map_yaml(const MapMetadata& m) {
  std::string out = "image: " + yaml_quoted(m.image.string()) + "\n";
  out += "resolution: " + yaml_real(m.resolution_m) + "\n";
  out += "origin: " + yaml_reals({m.origin.x(), m.origin.y(), m.origin.yaw()}) + "\n";
  out += std::string("negate: ") + (m.negate ? "1" : "0") + "\n";
  out += "occupied_thresh: " + yaml_real(m.occupied_thresh) + "\n";
  out += "free_thresh: " + yaml_real(m.free_thresh) + "\n";
  out += std::string("mode: ") + mode_name(m.mode) + "\n";
  return out;
}

void write_map(const fs::path& yaml_path, const GridMap<std::int8_t>& grid, MapMode mode) {
  if (grid.width() == 0 || grid.height() == 0) {
    throw IoError(yaml_path.string(), 0, "", "cannot write an empty map");
  }
  MapMetadata m;
  m.image = yaml_path.stem().string() + ".pgm";
  m.resolution_m = grid.limits().resolution_m();
  m.origin = Pose2(grid.limits().origin_m(), 0.0);
  m.mode = mode;
  const std::string pgm = format_pgm(image_from_occupancy(grid, mode));
  const fs::path image_path = yaml_path.parent_path() / m.image;
  write_file_atomic(image_path, pgm);
  try {
    write_file_atomic(yaml_path, format_map_yaml(m));
  } catch (...) {
    std::error_code ec;
    fs::remove(image_path, ec);
    throw;
  }
}

}  // namespace rfidslam::io
