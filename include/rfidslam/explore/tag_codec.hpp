// Binary layout of a tag's content in the 2048 bits (64 blocks x 32 bit) of an ISO 15693 HF tag:
// header, quantised relative cells, CRC-32; decoding that rejects corrupt, partially written and
// hostile images without ever trusting their counts. Layout: docs/exploration.md.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "rfidslam/explore/tag_memory.hpp"

namespace rfidslam::explore {

inline constexpr std::size_t kTagMemoryBytes = 256;  ///< 2048 bits
inline constexpr std::size_t kTagBlockBytes = 4;     ///< ISO 15693 block of 32 bits
inline constexpr std::uint16_t kTagMagic = 0x5246;   ///< "RF"
/// Version 1: header, V_tag, F_tag. Version 2 (written when the content has a coarse window):
/// version 1's header, the window's geometry, one bit per window cell, then V_tag and F_tag.
inline constexpr std::uint8_t kTagVersion = 2;
inline constexpr std::size_t kTagHeaderBits = 104;        ///< version 1's header (and 2's start)
inline constexpr std::size_t kTagCoarseHeaderBits = 40;   ///< version 2: cell, side, corner
inline constexpr std::size_t kTagCrcBits = 32;
inline constexpr double kTagAgeUnitS = 4.0;  ///< ages of visited locations in units of 4 s
inline constexpr std::size_t kTagRobotBits = 4;

/// The whole user memory of a tag.
using TagImage = std::array<std::uint8_t, kTagMemoryBytes>;

/// How locations are written: the resolution and radius go into the header, so a reader
/// decodes tags written with other settings.
struct TagCodecConfig {
  double resolution_m = 0.5;    ///< quantisation of relative cells [m], 0.01 .. 2.55
  double epsilon_m = 5.0;       ///< radius of the cells a tag carries [m], 0.1 .. 25.5
  double max_epsilon_m = 25.5;  ///< reader: larger radii in a header are rejected [m]
  std::uint32_t max_robots = 16;  ///< reader: robot ids must be below this (<= 16)
  void validate() const;          ///< throws ConfigError naming the bad fields
};

/// Bits per entry and how many entries fit, for one resolution and radius.
struct TagCapacity {
  int coordinate_bits = 0;          ///< per coordinate: offsets -m..m, m = ceil(eps / res)
  std::size_t visited_bits = 0;     ///< per visited location: x, y, age, robot
  std::size_t frontier_bits = 0;    ///< per frontier cell: x, y
  std::size_t payload_bits = 0;     ///< 2048 - header - CRC (- coarse header and bits)
  std::size_t max_visited = 0;      ///< when the tag holds visited locations only
  std::size_t max_frontiers = 0;    ///< when the tag holds frontier cells only
};
/// With coarse_cells > 0, what is left beside a coarse window of that side (version 2).
TagCapacity tag_capacity(double resolution_m, double epsilon_m, int coarse_cells = 0);

/// An encoded image and what did not fit.
struct EncodeResult {
  std::vector<std::uint8_t> bytes;  ///< a whole number of 32-bit blocks, at most 256 bytes
  std::size_t visited_written = 0;
  std::size_t visited_dropped = 0;
  std::size_t frontiers_written = 0;
  std::size_t frontiers_dropped = 0;
};

/// Encodes a tag's content. Entries beyond epsilon are not written; when the rest does not fit,
/// frontier cells (nearest to the tag first) get up to half the payload and visited locations
/// (newest first) the remainder, and either side's unused share goes to the other. Times are
/// saturated to the 24-bit field (0.1 s steps, ~19 days) and ages to 255 x 4 s. A coarse window
/// (content.coarse.cells > 0) is written whole, before the entries share the rest (version 2;
/// without one the image is version 1).
/// Throws std::invalid_argument for a robot id >= 16, a negative time, or a window that the
/// layout cannot hold (side > 32, cell not a multiple of 0.1 m up to 25.5 m, corner not within
/// (-side x cell, 0] of the tag or beyond 40.95 m, wrong number of cells).
EncodeResult encode_tag(const TagContent& content, const TagCodecConfig& config);

/// Why a tag image was accepted or rejected.
enum class DecodeStatus : std::uint8_t {
  kOk = 0,
  kBlank,             ///< fresh tag (no magic): not an error, nothing to read
  kTooShort,          ///< fewer bytes than a header and CRC
  kBadMagic,
  kBadVersion,
  kBadHeader,         ///< reserved bits set
  kBadLength,         ///< block count beyond the memory or not matching the counts
  kBadCrc,            ///< corrupt or partially written
  kBadGeometry,       ///< resolution or radius zero, too large, or resolution > radius; a
                      ///< coarse window of side 0 or > 32, cell 0, or not holding the tag
  kBadRobot,          ///< writer or entry robot id out of range
  kOffsetOutOfRange,  ///< a cell beyond epsilon
  kBadPadding,        ///< non-zero bits after the last entry
};
inline constexpr std::size_t kDecodeStatusCount = 12;
std::string_view to_string(DecodeStatus status);

struct DecodeResult {
  DecodeStatus status = DecodeStatus::kOk;
  std::optional<TagContent> content;  ///< set only when status == kOk
};

/// Decodes an image of any length (normally the 256 bytes of a tag). Never reads past the
/// span, never allocates more entries than the image can hold, never throws.
DecodeResult decode_tag(std::span<const std::uint8_t> image, const TagCodecConfig& config);

/// What a tag holds after a write of `image` that stopped after `blocks_written` blocks (the
/// robot drove out of range): the first blocks new, the rest as before.
TagImage partial_write(const TagImage& before,
                       const std::vector<std::uint8_t>& image,
                       std::size_t blocks_written);

/// Number of 32-bit blocks of an encoded image.
std::size_t block_count(const std::vector<std::uint8_t>& image);

/// CRC-32 (IEEE 802.3, reflected, as zlib's crc32).
std::uint32_t crc32(std::span<const std::uint8_t> bytes);

/// Counts of decoded images by status.
struct DecodeCounts {
  std::array<std::size_t, kDecodeStatusCount> by_status{};
  void add(DecodeStatus s) { ++by_status[static_cast<std::size_t>(s)]; }
  std::size_t operator[](DecodeStatus s) const { return by_status[static_cast<std::size_t>(s)]; }
  /// Rejected images: everything but kOk and kBlank.
  std::size_t rejected() const;
};

}  // namespace rfidslam::explore
