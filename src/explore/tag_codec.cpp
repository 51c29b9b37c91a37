// Tag memory codec: header, quantised cells, CRC-32; defensive decoding.
#include "rfidslam/explore/tag_codec.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>

#include "rfidslam/core/errors.hpp"

namespace rfidslam::explore {
namespace {

constexpr std::uint32_t kMaxTimeDs = (1u << 24) - 1;  // 24-bit field of deciseconds
constexpr std::uint32_t kMaxAge = 255;
constexpr std::size_t kMaxCount = 255;

constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}
constexpr std::array<std::uint32_t, 256> kCrcTable = make_crc_table();

/// Appends bit fields most significant bit first.
class BitWriter {
 public:
  void put(std::uint64_t value, std::size_t bits) {
    for (std::size_t i = bits; i-- > 0;) {
      if (bit_count_ % 8 == 0) bytes_.push_back(0);
      if ((value >> i) & 1u) bytes_.back() |= static_cast<std::uint8_t>(0x80u >> (bit_count_ % 8));
      ++bit_count_;
    }
  }
  std::size_t bit_count() const { return bit_count_; }
  std::vector<std::uint8_t>& bytes() { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
  std::size_t bit_count_ = 0;
};

/// Reads bit fields most significant bit first; reads past the end give zeros (callers check
/// lengths first, this is the second line of defence).
class BitReader {
 public:
  explicit BitReader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  std::uint32_t get(std::size_t bits) {
    std::uint32_t value = 0;
    for (std::size_t i = 0; i < bits; ++i, ++pos_) {
      const std::size_t byte = pos_ / 8;
      const std::uint32_t bit =
          byte < bytes_.size() ? (bytes_[byte] >> (7 - pos_ % 8)) & 1u : 0u;
      value = (value << 1) | bit;
    }
    return value;
  }
  std::size_t position() const { return pos_; }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
};

/// Layout values derived from the header's resolution [cm] and radius [dm].
struct Layout {
  double resolution_m = 0.0;
  double epsilon_m = 0.0;
  int half_range = 0;  ///< m: offsets are -m..m cells
  int coordinate_bits = 0;
  std::size_t visited_bits = 0;
  std::size_t frontier_bits = 0;
};

Layout make_layout(std::uint32_t resolution_cm, std::uint32_t epsilon_dm) {
  Layout l;
  l.resolution_m = resolution_cm / 100.0;
  l.epsilon_m = epsilon_dm / 10.0;
  l.half_range = static_cast<int>(std::ceil(l.epsilon_m / l.resolution_m - 1e-9));
  l.coordinate_bits = static_cast<int>(std::bit_width(static_cast<unsigned>(2 * l.half_range)));
  l.visited_bits = 2 * static_cast<std::size_t>(l.coordinate_bits) + 8 + kTagRobotBits;
  l.frontier_bits = 2 * static_cast<std::size_t>(l.coordinate_bits);
  return l;
}

/// `fixed_bits`: the header and, in version 2, the coarse window's header and cells.
std::size_t image_bits(std::size_t visited, std::size_t frontiers, const Layout& l,
                       std::size_t fixed_bits) {
  return fixed_bits + visited * l.visited_bits + frontiers * l.frontier_bits + kTagCrcBits;
}

/// Header and coarse bits of an image with a coarse window of side `cells` (0: version 1).
std::size_t fixed_bits(int cells) {
  if (cells <= 0) return kTagHeaderBits;
  return kTagHeaderBits + kTagCoarseHeaderBits + static_cast<std::size_t>(cells * cells);
}

constexpr std::uint32_t kMaxCornerCm = (1u << 12) - 1;

/// A coarse window's fields as stored: cell in dm, corner's distance to the tag in cm.
struct CoarseFields {
  std::uint32_t cell_dm = 0;
  std::uint32_t cells = 0;
  std::uint32_t corner_x_cm = 0;  ///< -corner_m.x in cm
  std::uint32_t corner_y_cm = 0;
};

/// The window's fields, or std::invalid_argument when the layout cannot hold it.
CoarseFields coarse_fields(const CoarseWindow& w) {
  const long cell_dm = std::lround(w.cell_m * 10.0);
  const long x_cm = std::lround(-w.corner_m.x() * 100.0);
  const long y_cm = std::lround(-w.corner_m.y() * 100.0);
  const long side_cm = cell_dm * 10 * w.cells;
  if (w.cells > kMaxCoarseCells || cell_dm < 1 || cell_dm > 255 ||
      std::abs(static_cast<double>(cell_dm) / 10.0 - w.cell_m) > 1e-6 ||
      w.explored.size() != static_cast<std::size_t>(w.cells * w.cells) || x_cm < 0 ||
      y_cm < 0 || x_cm > side_cm || y_cm > side_cm || x_cm > long{kMaxCornerCm} ||
      y_cm > long{kMaxCornerCm}) {
    throw std::invalid_argument("encode_tag: the coarse window does not fit the layout");
  }
  return {static_cast<std::uint32_t>(cell_dm), static_cast<std::uint32_t>(w.cells),
          static_cast<std::uint32_t>(x_cm), static_cast<std::uint32_t>(y_cm)};
}

/// True when a stored window is one the encoder could have written.
bool valid_coarse(const CoarseFields& f) {
  const std::uint32_t side_cm = f.cell_dm * 10 * f.cells;
  return f.cell_dm > 0 && f.cells > 0 && f.cells <= static_cast<std::uint32_t>(kMaxCoarseCells) &&
         f.corner_x_cm <= side_cm && f.corner_y_cm <= side_cm;
}

std::size_t blocks_for_bits(std::size_t bits) { return (bits + 31) / 32; }

/// Entry counts that fit: frontiers get up to half the payload, visited the rest, and the
/// unused share of either side goes to the other.
std::pair<std::size_t, std::size_t> fitting_counts(std::size_t visited, std::size_t frontiers,
                                                   const Layout& l, std::size_t fixed) {
  const std::size_t payload = kTagMemoryBytes * 8 - fixed - kTagCrcBits;
  visited = std::min(visited, kMaxCount);
  frontiers = std::min(frontiers, kMaxCount);
  std::size_t f = std::min(frontiers, payload / 2 / l.frontier_bits);
  const std::size_t v = std::min(visited, (payload - f * l.frontier_bits) / l.visited_bits);
  f = std::min(frontiers, (payload - v * l.visited_bits) / l.frontier_bits);
  return {v, f};
}

std::uint32_t quantise_offset(double value_m, const Layout& l) {
  return static_cast<std::uint32_t>(std::lround(value_m / l.resolution_m) + l.half_range);
}

}  // namespace

void TagCodecConfig::validate() const {
  std::string bad;
  if (!(resolution_m >= 0.01 && resolution_m <= 2.55)) bad += " resolution_m";
  if (!(epsilon_m >= 0.1 && epsilon_m <= 25.5 && epsilon_m >= resolution_m)) bad += " epsilon_m";
  if (!(max_epsilon_m >= 0.1 && max_epsilon_m <= 25.5)) bad += " max_epsilon_m";
  if (max_robots == 0 || max_robots > (1u << kTagRobotBits)) bad += " max_robots";
  if (!bad.empty()) throw ConfigError("TagCodecConfig: invalid" + bad);
}

TagCapacity tag_capacity(double resolution_m, double epsilon_m, int coarse_cells) {
  const Layout l = make_layout(static_cast<std::uint32_t>(std::lround(resolution_m * 100.0)),
                               static_cast<std::uint32_t>(std::lround(epsilon_m * 10.0)));
  TagCapacity c;
  c.coordinate_bits = l.coordinate_bits;
  c.visited_bits = l.visited_bits;
  c.frontier_bits = l.frontier_bits;
  c.payload_bits = kTagMemoryBytes * 8 - fixed_bits(coarse_cells) - kTagCrcBits;
  c.max_visited = std::min(kMaxCount, c.payload_bits / c.visited_bits);
  c.max_frontiers = std::min(kMaxCount, c.payload_bits / c.frontier_bits);
  return c;
}

std::uint32_t crc32(std::span<const std::uint8_t> bytes) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (const std::uint8_t b : bytes) c = kCrcTable[(c ^ b) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

EncodeResult encode_tag(const TagContent& content, const TagCodecConfig& config) {
  config.validate();
  if (content.writer.value >= (1u << kTagRobotBits)) {
    throw std::invalid_argument("encode_tag: writer robot id must be < 16");
  }
  if (!(content.t_s >= 0.0)) throw std::invalid_argument("encode_tag: negative time");
  const std::uint32_t resolution_cm = static_cast<std::uint32_t>(std::lround(config.resolution_m * 100));
  const std::uint32_t epsilon_dm = static_cast<std::uint32_t>(std::lround(config.epsilon_m * 10));
  const Layout l = make_layout(resolution_cm, epsilon_dm);

  // Candidates within epsilon, in the order they are kept when the tag is full.
  std::vector<TagVisited> visited;
  for (const TagVisited& v : content.visited) {
    if (v.robot.value >= (1u << kTagRobotBits)) {
      throw std::invalid_argument("encode_tag: robot id of a visited location must be < 16");
    }
    if (v.offset_m.norm() < l.epsilon_m) visited.push_back(v);
  }
  std::stable_sort(visited.begin(), visited.end(),
                   [](const TagVisited& a, const TagVisited& b) { return a.t_s > b.t_s; });
  std::vector<Vec2> frontiers;
  for (const Vec2& f : content.frontiers) {
    if (f.norm() < l.epsilon_m) frontiers.push_back(f);
  }
  std::stable_sort(frontiers.begin(), frontiers.end(),
                   [](const Vec2& a, const Vec2& b) { return a.norm() < b.norm(); });
  const CoarseWindow& window = content.coarse;
  const bool coarse = window.cells > 0;
  const CoarseFields fields = coarse ? coarse_fields(window) : CoarseFields{};
  const std::size_t fixed = fixed_bits(window.cells);
  const auto [n_visited, n_frontiers] =
      fitting_counts(visited.size(), frontiers.size(), l, fixed);
  const std::size_t blocks = blocks_for_bits(image_bits(n_visited, n_frontiers, l, fixed));

  const std::uint32_t time_ds =
      static_cast<std::uint32_t>(std::min<double>(std::round(content.t_s * 10.0), kMaxTimeDs));
  const double header_t = time_ds / 10.0;
  BitWriter w;
  w.put(kTagMagic, 16);
  w.put(coarse ? 2 : 1, 4);
  w.put(0, 4);  // reserved flags
  w.put(content.writer.value, 8);
  w.put(content.sequence, 8);
  w.put(time_ds, 24);
  w.put(resolution_cm, 8);
  w.put(epsilon_dm, 8);
  w.put(n_visited, 8);
  w.put(n_frontiers, 8);
  w.put(blocks, 8);
  if (coarse) {
    w.put(fields.cell_dm, 8);
    w.put(fields.cells, 8);
    w.put(fields.corner_x_cm, 12);
    w.put(fields.corner_y_cm, 12);
    for (const std::uint8_t e : window.explored) w.put(e != 0 ? 1 : 0, 1);
  }
  const auto bits = static_cast<std::size_t>(l.coordinate_bits);
  for (std::size_t i = 0; i < n_visited; ++i) {
    const TagVisited& v = visited[i];
    const double age = std::clamp(std::round((header_t - v.t_s) / kTagAgeUnitS), 0.0,
                                  static_cast<double>(kMaxAge));
    w.put(quantise_offset(v.offset_m.x(), l), bits);
    w.put(quantise_offset(v.offset_m.y(), l), bits);
    w.put(static_cast<std::uint32_t>(age), 8);
    w.put(v.robot.value, kTagRobotBits);
  }
  for (std::size_t i = 0; i < n_frontiers; ++i) {
    w.put(quantise_offset(frontiers[i].x(), l), bits);
    w.put(quantise_offset(frontiers[i].y(), l), bits);
  }
  w.put(0, blocks * 32 - kTagCrcBits - w.bit_count());  // zero padding up to the CRC
  w.put(crc32(w.bytes()), 32);

  EncodeResult result;
  result.bytes = std::move(w.bytes());
  result.visited_written = n_visited;
  result.visited_dropped = content.visited.size() - n_visited;
  result.frontiers_written = n_frontiers;
  result.frontiers_dropped = content.frontiers.size() - n_frontiers;
  return result;
}

DecodeResult decode_tag(std::span<const std::uint8_t> image, const TagCodecConfig& config) {
  auto reject = [](DecodeStatus s) { return DecodeResult{s, std::nullopt}; };
  if (image.size() < (kTagHeaderBits + kTagCrcBits + 7) / 8) return reject(DecodeStatus::kTooShort);
  BitReader r(image);
  const std::uint32_t magic = r.get(16);
  if (magic != kTagMagic) {
    const bool blank = std::all_of(image.begin(), image.end(), [](std::uint8_t b) { return b == 0; });
    return reject(blank ? DecodeStatus::kBlank : DecodeStatus::kBadMagic);
  }
  const std::uint32_t version = r.get(4);
  if (version != 1 && version != 2) return reject(DecodeStatus::kBadVersion);
  if (r.get(4) != 0) return reject(DecodeStatus::kBadHeader);
  TagContent content;
  content.writer = RobotId{r.get(8)};
  content.sequence = static_cast<std::uint8_t>(r.get(8));
  content.t_s = r.get(24) / 10.0;
  const std::uint32_t resolution_cm = r.get(8);
  const std::uint32_t epsilon_dm = r.get(8);
  const std::size_t n_visited = r.get(8);
  const std::size_t n_frontiers = r.get(8);
  const std::size_t blocks = r.get(8);
  CoarseFields coarse;  // reads past a short image give zeros: the length check follows
  if (version == 2) {
    coarse.cell_dm = r.get(8);
    coarse.cells = r.get(8);
    coarse.corner_x_cm = r.get(12);
    coarse.corner_y_cm = r.get(12);
  }
  const std::size_t header_bits = kTagHeaderBits + (version == 2 ? kTagCoarseHeaderBits : 0);
  if (blocks * kTagBlockBytes > image.size() || blocks * kTagBlockBytes > kTagMemoryBytes ||
      blocks * 32 < header_bits + kTagCrcBits) {
    return reject(DecodeStatus::kBadLength);
  }
  const std::span<const std::uint8_t> body = image.first(blocks * kTagBlockBytes - 4);
  const std::span<const std::uint8_t> stored = image.subspan(body.size(), 4);
  const std::uint32_t stored_crc = (std::uint32_t{stored[0]} << 24) | (std::uint32_t{stored[1]} << 16) |
                                   (std::uint32_t{stored[2]} << 8) | std::uint32_t{stored[3]};
  if (crc32(body) != stored_crc) return reject(DecodeStatus::kBadCrc);
  if (resolution_cm == 0 || epsilon_dm == 0 || epsilon_dm / 10.0 > config.max_epsilon_m ||
      resolution_cm * 10 > epsilon_dm * 100) {
    return reject(DecodeStatus::kBadGeometry);
  }
  if (version == 2 && !valid_coarse(coarse)) return reject(DecodeStatus::kBadGeometry);
  if (content.writer.value >= config.max_robots) return reject(DecodeStatus::kBadRobot);
  const Layout l = make_layout(resolution_cm, epsilon_dm);
  const int cells = static_cast<int>(coarse.cells);
  if (blocks_for_bits(image_bits(n_visited, n_frontiers, l, fixed_bits(cells))) != blocks) {
    return reject(DecodeStatus::kBadLength);
  }
  if (version == 2) {
    CoarseWindow& window = content.coarse;
    window.cell_m = coarse.cell_dm / 10.0;
    window.cells = cells;
    window.corner_m = -0.01 * Vec2(coarse.corner_x_cm, coarse.corner_y_cm);
    window.explored.reserve(static_cast<std::size_t>(cells * cells));
    for (int i = 0; i < cells * cells; ++i) {
      window.explored.push_back(static_cast<std::uint8_t>(r.get(1)));
    }
  }
  const auto bits = static_cast<std::size_t>(l.coordinate_bits);
  const double max_norm = l.epsilon_m + l.resolution_m * std::sqrt(0.5) + 1e-9;
  auto read_offset = [&]() -> std::optional<Vec2> {
    const int ix = static_cast<int>(r.get(bits)) - l.half_range;
    const int iy = static_cast<int>(r.get(bits)) - l.half_range;
    if (std::abs(ix) > l.half_range || std::abs(iy) > l.half_range) return std::nullopt;
    const Vec2 offset = l.resolution_m * Vec2(ix, iy);
    if (offset.norm() > max_norm) return std::nullopt;
    return offset;
  };
  for (std::size_t i = 0; i < n_visited; ++i) {
    const std::optional<Vec2> offset = read_offset();
    const double age = r.get(8) * kTagAgeUnitS;
    const RobotId robot{r.get(kTagRobotBits)};
    if (!offset) return reject(DecodeStatus::kOffsetOutOfRange);
    if (robot.value >= config.max_robots) return reject(DecodeStatus::kBadRobot);
    content.visited.push_back({*offset, content.t_s - age, robot});
  }
  for (std::size_t i = 0; i < n_frontiers; ++i) {
    const std::optional<Vec2> offset = read_offset();
    if (!offset) return reject(DecodeStatus::kOffsetOutOfRange);
    content.frontiers.push_back(*offset);
  }
  if (r.get(body.size() * 8 - r.position()) != 0) return reject(DecodeStatus::kBadPadding);
  return {DecodeStatus::kOk, std::move(content)};
}

TagImage partial_write(const TagImage& before,
                       const std::vector<std::uint8_t>& image,
                       std::size_t blocks_written) {
  TagImage after = before;
  const std::size_t bytes = std::min({blocks_written * kTagBlockBytes, image.size(), after.size()});
  std::copy_n(image.begin(), bytes, after.begin());
  return after;
}

std::size_t block_count(const std::vector<std::uint8_t>& image) {
  return (image.size() + kTagBlockBytes - 1) / kTagBlockBytes;
}

std::string_view to_string(DecodeStatus status) {
  static constexpr std::array<std::string_view, kDecodeStatusCount> kNames{
      "ok",         "blank",      "too_short", "bad_magic",          "bad_version",
      "bad_header", "bad_length", "bad_crc",   "bad_geometry",       "bad_robot",
      "offset_out_of_range",      "bad_padding"};
  return kNames[static_cast<std::size_t>(status)];
}

std::size_t DecodeCounts::rejected() const {
  std::size_t n = 0;
  for (std::size_t i = 0; i < kDecodeStatusCount; ++i) {
    if (i != static_cast<std::size_t>(DecodeStatus::kOk) &&
        i != static_cast<std::size_t>(DecodeStatus::kBlank)) {
      n += by_status[i];
    }
  }
  return n;
}

}  // namespace rfidslam::explore
