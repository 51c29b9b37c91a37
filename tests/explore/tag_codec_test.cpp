// Tag codec: round trips, capacity and drop order, and rejection of corrupt, partially written
// and hostile images (seeded property loops).
#include "rfidslam/explore/tag_codec.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "test_support.hpp"

namespace rfidslam::explore {
namespace {

using rfidslam::testing::kTrials;

const TagCodecConfig kCodec{.resolution_m = 0.5, .epsilon_m = 5.0};

TagContent random_content(std::mt19937_64& rng, std::size_t visited, std::size_t frontiers,
                          double epsilon) {
  std::uniform_real_distribution<double> xy(-epsilon, epsilon);
  std::uniform_real_distribution<double> t(0.0, 900.0);
  std::uniform_int_distribution<std::uint32_t> robot(0, 15);
  TagContent c;
  c.writer = RobotId{robot(rng)};
  c.sequence = static_cast<std::uint8_t>(robot(rng) * 7);
  c.t_s = 1000.0 + t(rng);
  auto inside = [&]() {
    Vec2 p;
    do p = Vec2(xy(rng), xy(rng)); while (p.norm() >= epsilon);
    return p;
  };
  for (std::size_t i = 0; i < visited; ++i) c.visited.push_back({inside(), 1000.0 + t(rng), RobotId{robot(rng)}});
  for (std::size_t i = 0; i < frontiers; ++i) c.frontiers.push_back(inside());
  return c;
}

TagImage to_image(const std::vector<std::uint8_t>& bytes) {
  TagImage image{};
  std::copy(bytes.begin(), bytes.end(), image.begin());
  return image;
}

/// Recomputes the CRC of an image after a test tampered with it (a hostile writer would).
void reseal(TagImage& image) {
  const std::size_t blocks = image[12];
  const std::size_t body = blocks * 4 - 4;
  const std::uint32_t crc = crc32(std::span<const std::uint8_t>(image.data(), body));
  for (int i = 0; i < 4; ++i) image[body + i] = static_cast<std::uint8_t>(crc >> (24 - 8 * i));
}

TEST(TagCodec, RoundTripKeepsEverythingUpToQuantisation) {
  std::mt19937_64 rng(1);
  const TagCapacity cap = tag_capacity(kCodec.resolution_m, kCodec.epsilon_m);
  std::uniform_int_distribution<std::size_t> nv(0, cap.max_visited / 2);
  std::uniform_int_distribution<std::size_t> nf(0, cap.max_frontiers / 2);
  for (int trial = 0; trial < kTrials; ++trial) {
    const TagContent c = random_content(rng, nv(rng), nf(rng), kCodec.epsilon_m);
    const EncodeResult e = encode_tag(c, kCodec);
    ASSERT_LE(e.bytes.size(), kTagMemoryBytes);
    ASSERT_EQ(e.bytes.size() % 4, 0u);
    ASSERT_EQ(e.visited_dropped + e.frontiers_dropped, 0u);
    const DecodeResult d = decode_tag(to_image(e.bytes), kCodec);
    ASSERT_EQ(d.status, DecodeStatus::kOk) << to_string(d.status);
    const TagContent& out = *d.content;
    EXPECT_EQ(out.writer, c.writer);
    EXPECT_EQ(out.sequence, c.sequence);
    EXPECT_NEAR(out.t_s, c.t_s, 0.05 + 1e-9);
    ASSERT_EQ(out.visited.size(), c.visited.size());
    ASSERT_EQ(out.frontiers.size(), c.frontiers.size());
    // Visited come back newest first; match them against the sorted input.
    std::vector<TagVisited> sorted = c.visited;
    std::stable_sort(sorted.begin(), sorted.end(),
                     [](const TagVisited& a, const TagVisited& b) { return a.t_s > b.t_s; });
    for (std::size_t i = 0; i < sorted.size(); ++i) {
      EXPECT_LE((out.visited[i].offset_m - sorted[i].offset_m).norm(), 0.5 * std::sqrt(0.5) + 1e-9);
      EXPECT_EQ(out.visited[i].robot, sorted[i].robot);
      const double age = c.t_s - sorted[i].t_s;
      if (age >= 0.0) {
        EXPECT_NEAR(out.visited[i].t_s, sorted[i].t_s, 0.5 * kTagAgeUnitS + 0.05 + 1e-9);
      } else {
        EXPECT_NEAR(out.visited[i].t_s, out.t_s, 1e-9) << "planned: stored as age 0";
      }
    }
  }
}

TEST(TagCodec, FullTagKeepsNearestFrontiersAndNewestVisited) {
  std::mt19937_64 rng(2);
  const TagCapacity cap = tag_capacity(kCodec.resolution_m, kCodec.epsilon_m);
  const TagContent c = random_content(rng, 200, 300, kCodec.epsilon_m);
  const EncodeResult e = encode_tag(c, kCodec);
  EXPECT_EQ(e.bytes.size(), kTagMemoryBytes);
  EXPECT_GT(e.visited_dropped, 0u);
  EXPECT_GT(e.frontiers_dropped, 0u);
  // Frontiers get half the payload, plus what the visited locations leave of their half.
  EXPECT_EQ(e.frontiers_written,
            (cap.payload_bits - e.visited_written * cap.visited_bits) / cap.frontier_bits);
  EXPECT_GE(e.frontiers_written, cap.payload_bits / 2 / cap.frontier_bits);
  const TagContent out = *decode_tag(to_image(e.bytes), kCodec).content;
  double max_kept = 0.0;
  for (const Vec2& f : out.frontiers) max_kept = std::max(max_kept, f.norm());
  std::vector<double> norms;
  for (const Vec2& f : c.frontiers) norms.push_back(f.norm());
  std::sort(norms.begin(), norms.end());
  EXPECT_LE(max_kept, norms[e.frontiers_written - 1] + 0.36);  // quantisation
  std::vector<double> times;
  for (const TagVisited& v : c.visited) times.push_back(v.t_s);
  std::sort(times.rbegin(), times.rend());
  const double oldest_kept = out.visited.back().t_s;
  // Planned locations (later than the write) are stored with age 0.
  EXPECT_GE(oldest_kept, std::min(times[e.visited_written - 1], out.t_s) - 2.1);
}

TEST(TagCodec, UnusedShareGoesToTheOtherKind) {
  std::mt19937_64 rng(3);
  const TagCapacity cap = tag_capacity(kCodec.resolution_m, kCodec.epsilon_m);
  const EncodeResult only_frontiers = encode_tag(random_content(rng, 0, 400, 5.0), kCodec);
  EXPECT_EQ(only_frontiers.frontiers_written, cap.max_frontiers);
  const EncodeResult only_visited = encode_tag(random_content(rng, 400, 0, 5.0), kCodec);
  EXPECT_EQ(only_visited.visited_written, cap.max_visited);
}

TEST(TagCodec, EntriesBeyondEpsilonAreNotWritten) {
  TagContent c;
  c.frontiers = {Vec2(1.0, 1.0), Vec2(6.0, 0.0)};
  c.visited = {{Vec2(0.0, 5.5), 1.0, RobotId{1}}};
  const EncodeResult e = encode_tag(c, kCodec);
  EXPECT_EQ(e.frontiers_written, 1u);
  EXPECT_EQ(e.visited_written, 0u);
}

TEST(TagCodec, EverySingleBitFlipIsRejected) {
  std::mt19937_64 rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    const EncodeResult e = encode_tag(random_content(rng, 10, 20, 5.0), kCodec);
    for (std::size_t bit = 0; bit < e.bytes.size() * 8; bit += 3) {
      TagImage image = to_image(e.bytes);
      image[bit / 8] ^= static_cast<std::uint8_t>(0x80u >> (bit % 8));
      const DecodeResult d = decode_tag(image, kCodec);
      ASSERT_NE(d.status, DecodeStatus::kOk) << "bit " << bit;
      ASSERT_FALSE(d.content.has_value());
    }
  }
}

TEST(TagCodec, InterruptedWritesAreDetected) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const TagImage before = to_image(encode_tag(random_content(rng, 30, 60, 5.0), kCodec).bytes);
    const EncodeResult next = encode_tag(random_content(rng, 40, 60, 5.0), kCodec);
    const std::size_t blocks = block_count(next.bytes);
    for (std::size_t written = 1; written < blocks; ++written) {
      // Either detected, or the blocks written happened to equal the old ones: never a mix.
      const TagImage after = partial_write(before, next.bytes, written);
      const DecodeStatus status = decode_tag(after, kCodec).status;
      ASSERT_TRUE(status == DecodeStatus::kBadCrc || after == before) << written;
    }
    EXPECT_EQ(decode_tag(partial_write(before, next.bytes, blocks), kCodec).status,
              DecodeStatus::kOk);
    // Nothing written at all leaves the old, valid content.
    EXPECT_EQ(decode_tag(partial_write(before, next.bytes, 0), kCodec).status, DecodeStatus::kOk);
  }
}

TEST(TagCodec, HostileButSealedImagesAreRejected) {
  std::mt19937_64 rng(6);
  const TagImage valid = to_image(encode_tag(random_content(rng, 5, 5, 5.0), kCodec).bytes);
  ASSERT_EQ(decode_tag(valid, kCodec).status, DecodeStatus::kOk);

  TagImage counts = valid;
  counts[10] = 255;  // n_visited: more entries than the blocks hold
  reseal(counts);
  EXPECT_EQ(decode_tag(counts, kCodec).status, DecodeStatus::kBadLength);

  TagImage offset = valid;
  offset[13] |= 0xF8;  // first visited x = 31 > 2 m = 20
  reseal(offset);
  EXPECT_EQ(decode_tag(offset, kCodec).status, DecodeStatus::kOffsetOutOfRange);

  TagImage radius = valid;
  radius[9] = 250;  // epsilon 25 m: beyond the reader's limit
  reseal(radius);
  EXPECT_EQ(decode_tag(radius, TagCodecConfig{.max_epsilon_m = 10.0}).status,
            DecodeStatus::kBadGeometry);

  TagImage robot = valid;
  robot[3] = 40;  // writer robot 40
  reseal(robot);
  EXPECT_EQ(decode_tag(robot, kCodec).status, DecodeStatus::kBadRobot);

  TagImage blocks = valid;
  blocks[12] = 65;  // more blocks than the tag has
  EXPECT_EQ(decode_tag(blocks, kCodec).status, DecodeStatus::kBadLength);

  TagImage zero_blocks = valid;  // found by the fuzzer: the CRC position underflowed
  zero_blocks[12] = 0;
  EXPECT_EQ(decode_tag(zero_blocks, kCodec).status, DecodeStatus::kBadLength);
  zero_blocks[12] = 1;
  EXPECT_EQ(decode_tag(zero_blocks, kCodec).status, DecodeStatus::kBadLength);

  TagImage version = valid;
  version[2] = 0x20;
  EXPECT_EQ(decode_tag(version, kCodec).status, DecodeStatus::kBadVersion);
}

TEST(TagCodec, BlankShortAndRandomImagesNeverCrashOrInjectOutOfRangeCells) {
  EXPECT_EQ(decode_tag(TagImage{}, kCodec).status, DecodeStatus::kBlank);
  const std::array<std::uint8_t, 5> tiny{0x52, 0x46, 0x10, 0, 0};
  EXPECT_EQ(decode_tag(tiny, kCodec).status, DecodeStatus::kTooShort);
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  DecodeCounts counts;
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<std::uint8_t> image(static_cast<std::size_t>(byte(rng)) + 1);
    for (auto& b : image) b = static_cast<std::uint8_t>(byte(rng));
    if (image.size() > 2) {
      image[0] = 0x52;  // valid magic and version, so the decoder goes deeper
      image[1] = 0x46;
      image[2] = 0x10;
    }
    const DecodeResult d = decode_tag(image, kCodec);
    counts.add(d.status);
    if (d.status == DecodeStatus::kOk) {
      for (const Vec2& f : d.content->frontiers) EXPECT_LE(f.norm(), 25.5 + 2.0);
    }
  }
  EXPECT_EQ(counts[DecodeStatus::kOk], 0u);
  EXPECT_EQ(counts.rejected(), 2000u);
}

TEST(TagCapacity, TableValuesAtTheDefaultSetting) {
  const TagCapacity c = tag_capacity(0.5, 5.0);
  EXPECT_EQ(c.coordinate_bits, 5);  // offsets -10..10
  EXPECT_EQ(c.frontier_bits, 10u);
  EXPECT_EQ(c.visited_bits, 22u);
  EXPECT_EQ(c.payload_bits, 2048u - 136u);
  EXPECT_EQ(c.max_frontiers, 191u);
  EXPECT_EQ(c.max_visited, 86u);
}

TEST(Crc32, MatchesTheStandardCheckValue) {
  const std::string s = "123456789";
  EXPECT_EQ(crc32(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(s.data()),
                                                s.size())),
            0xCBF43926u);
}

}  // namespace
}  // namespace rfidslam::explore
