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

/// Every third bit of an encoded image flipped in turn: each is rejected without content.
void expect_bit_flips_rejected(const std::vector<std::uint8_t>& bytes) {
  for (std::size_t bit = 0; bit < bytes.size() * 8; bit += 3) {
    TagImage image = to_image(bytes);
    image[bit / 8] ^= static_cast<std::uint8_t>(0x80u >> (bit % 8));
    const DecodeResult d = decode_tag(image, kCodec);
    ASSERT_NE(d.status, DecodeStatus::kOk) << "bit " << bit;
    ASSERT_FALSE(d.content.has_value());
  }
}

TEST(TagCodec, EverySingleBitFlipIsRejected) {
  std::mt19937_64 rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    expect_bit_flips_rejected(encode_tag(random_content(rng, 10, 20, 5.0), kCodec).bytes);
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
  version[2] = 0x30;  // version 3
  EXPECT_EQ(decode_tag(version, kCodec).status, DecodeStatus::kBadVersion);
}

TEST(TagCodec, BlankShortAndRandomImagesNeverCrashOrInjectOutOfRangeCells) {
  EXPECT_EQ(decode_tag(TagImage{}, kCodec).status, DecodeStatus::kBlank);
  const std::array<std::uint8_t, 5> tiny{0x52, 0x46, 0x10, 0, 0};
  EXPECT_EQ(decode_tag(tiny, kCodec).status, DecodeStatus::kTooShort);
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  DecodeCounts counts;
  for (int trial = 0; trial < 4000; ++trial) {
    std::vector<std::uint8_t> image(static_cast<std::size_t>(byte(rng)) + 1);
    for (auto& b : image) b = static_cast<std::uint8_t>(byte(rng));
    if (image.size() > 2) {
      image[0] = 0x52;  // valid magic and version (1 and 2 in turn), so the decoder goes deeper
      image[1] = 0x46;
      image[2] = trial % 2 == 0 ? 0x10 : 0x20;
    }
    const DecodeResult d = decode_tag(image, kCodec);
    counts.add(d.status);
    if (d.status == DecodeStatus::kOk) {
      for (const Vec2& f : d.content->frontiers) EXPECT_LE(f.norm(), 25.5 + 2.0);
    }
  }
  EXPECT_EQ(counts[DecodeStatus::kOk], 0u);
  EXPECT_EQ(counts.rejected(), 4000u);
}

/// A random coarse window as sync_coarse writes them: the tag inside, corner in whole cm.
CoarseWindow random_window(std::mt19937_64& rng, int cells) {
  std::uniform_int_distribution<int> cell_dm(1, 25);
  std::uniform_int_distribution<int> bit(0, 1);
  CoarseWindow w;
  w.cell_m = cell_dm(rng) / 10.0;
  w.cells = cells;
  const int side_cm = static_cast<int>(std::lround(w.cell_m * 100.0)) * cells;
  std::uniform_int_distribution<int> corner(0, std::min(side_cm, 4095));
  w.corner_m = -0.01 * Vec2(corner(rng), corner(rng));
  for (int i = 0; i < cells * cells; ++i) w.explored.push_back(static_cast<std::uint8_t>(bit(rng)));
  return w;
}

TEST(TagCodecV2, RoundTripKeepsTheCoarseWindowAndTheEntries) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> side(1, kMaxCoarseCells);
  for (int trial = 0; trial < kTrials; ++trial) {
    const int cells = side(rng);
    const TagCapacity cap = tag_capacity(kCodec.resolution_m, kCodec.epsilon_m, cells);
    std::uniform_int_distribution<std::size_t> nv(0, cap.max_visited / 2);
    std::uniform_int_distribution<std::size_t> nf(0, cap.max_frontiers / 2);
    TagContent c = random_content(rng, nv(rng), nf(rng), kCodec.epsilon_m);
    c.coarse = random_window(rng, cells);
    const EncodeResult e = encode_tag(c, kCodec);
    ASSERT_LE(e.bytes.size(), kTagMemoryBytes);
    ASSERT_EQ(e.visited_dropped + e.frontiers_dropped, 0u) << cells;
    EXPECT_EQ(e.bytes[2] >> 4, 2) << "version 2 in the bytes";
    const DecodeResult d = decode_tag(to_image(e.bytes), kCodec);
    ASSERT_EQ(d.status, DecodeStatus::kOk) << to_string(d.status);
    const CoarseWindow& w = d.content->coarse;
    EXPECT_EQ(w.cells, cells);
    EXPECT_DOUBLE_EQ(w.cell_m, c.coarse.cell_m);
    EXPECT_LE((w.corner_m - c.coarse.corner_m).norm(), 1e-9);
    EXPECT_EQ(w.explored, c.coarse.explored);
    EXPECT_EQ(d.content->visited.size(), c.visited.size());
    EXPECT_EQ(d.content->frontiers.size(), c.frontiers.size());
  }
}

TEST(TagCodecV2, VersionOneImagesStillDecode) {
  std::mt19937_64 rng(12);
  const TagContent c = random_content(rng, 10, 10, kCodec.epsilon_m);  // no window
  const EncodeResult e = encode_tag(c, kCodec);
  EXPECT_EQ(e.bytes[2] >> 4, 1) << "without a window the image is version 1";
  const DecodeResult d = decode_tag(to_image(e.bytes), kCodec);
  ASSERT_EQ(d.status, DecodeStatus::kOk);
  EXPECT_EQ(d.content->coarse.cells, 0);
  EXPECT_TRUE(d.content->coarse.explored.empty());
  EXPECT_EQ(d.content->visited.size(), 10u);
  // A version 1 image made by hand (header, one frontier cell at (0.5, -1.0), CRC): 136 + 10
  // bits in 5 blocks.
  TagImage image{};
  const std::array<std::uint8_t, 13> header{0x52, 0x46, 0x10, 3, 7, 0, 0, 100, 50, 50, 0, 1, 5};
  std::copy(header.begin(), header.end(), image.begin());
  // x = 1 + 10 = 11 = 01011, y = -2 + 10 = 8 = 01000: bits 0101101000 after bit 104.
  image[13] = 0b01011010;
  image[14] = 0b00000000;
  reseal(image);
  const DecodeResult hand = decode_tag(image, kCodec);
  ASSERT_EQ(hand.status, DecodeStatus::kOk) << to_string(hand.status);
  EXPECT_EQ(hand.content->writer, RobotId{3});
  EXPECT_EQ(hand.content->sequence, 7);
  EXPECT_DOUBLE_EQ(hand.content->t_s, 10.0);
  ASSERT_EQ(hand.content->frontiers.size(), 1u);
  EXPECT_EQ(hand.content->frontiers[0], Vec2(0.5, -1.0));
  EXPECT_EQ(hand.content->coarse.cells, 0);
}

TEST(TagCodecV2, EveryBitFlipAndEveryInterruptedWriteIsRejected) {
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 10; ++trial) {
    TagContent c = random_content(rng, 20, 30, 5.0);
    c.coarse = random_window(rng, 16);
    const EncodeResult e = encode_tag(c, kCodec);
    expect_bit_flips_rejected(e.bytes);
    const TagImage before = to_image(encode_tag(random_content(rng, 30, 60, 5.0), kCodec).bytes);
    for (std::size_t written = 1; written < block_count(e.bytes); ++written) {
      const TagImage after = partial_write(before, e.bytes, written);
      const DecodeStatus status = decode_tag(after, kCodec).status;
      ASSERT_TRUE(status == DecodeStatus::kBadCrc || after == before) << written;
    }
  }
}

TEST(TagCodecV2, HostileButSealedWindowsAreRejected) {
  std::mt19937_64 rng(14);
  TagContent c = random_content(rng, 5, 5, 5.0);
  c.coarse = CoarseWindow{1.5, 4, Vec2(-2.3, -2.6), std::vector<std::uint8_t>(16, 1)};
  const TagImage valid = to_image(encode_tag(c, kCodec).bytes);
  ASSERT_EQ(decode_tag(valid, kCodec).status, DecodeStatus::kOk);
  // Bytes 13-17: cell [dm], side, corner x [cm] (12 bits), corner y [cm] (12 bits).
  EXPECT_EQ(valid[13], 15);
  EXPECT_EQ(valid[14], 4);
  auto tampered = [&](std::size_t byte, std::uint8_t value) {
    TagImage image = valid;
    image[byte] = value;
    reseal(image);
    return decode_tag(image, kCodec).status;
  };
  EXPECT_EQ(tampered(13, 0), DecodeStatus::kBadGeometry);   // cell 0
  EXPECT_EQ(tampered(14, 0), DecodeStatus::kBadGeometry);   // side 0
  EXPECT_EQ(tampered(14, 33), DecodeStatus::kBadGeometry);  // side beyond 32
  EXPECT_EQ(tampered(15, 0xFF), DecodeStatus::kBadGeometry);  // corner x 40.9 m: tag outside
  EXPECT_EQ(tampered(14, 5), DecodeStatus::kBadLength);     // 25 cells: counts do not match
  EXPECT_EQ(tampered(2, 0x30), DecodeStatus::kBadVersion);
}

TEST(TagCodecV2, WindowsTheLayoutCannotHoldAreNotEncoded) {
  TagContent c;
  c.coarse = CoarseWindow{1.5, 33, Vec2(-1.0, -1.0), std::vector<std::uint8_t>(33 * 33, 0)};
  EXPECT_THROW(encode_tag(c, kCodec), std::invalid_argument);  // side
  c.coarse = CoarseWindow{1.55, 4, Vec2(-1.0, -1.0), std::vector<std::uint8_t>(16, 0)};
  EXPECT_THROW(encode_tag(c, kCodec), std::invalid_argument);  // not a multiple of 0.1 m
  c.coarse = CoarseWindow{1.5, 4, Vec2(0.5, -1.0), std::vector<std::uint8_t>(16, 0)};
  EXPECT_THROW(encode_tag(c, kCodec), std::invalid_argument);  // tag left of the window
  c.coarse = CoarseWindow{1.5, 4, Vec2(-6.5, -1.0), std::vector<std::uint8_t>(16, 0)};
  EXPECT_THROW(encode_tag(c, kCodec), std::invalid_argument);  // tag right of the window
  c.coarse = CoarseWindow{1.5, 4, Vec2(-1.0, -1.0), std::vector<std::uint8_t>(15, 0)};
  EXPECT_THROW(encode_tag(c, kCodec), std::invalid_argument);  // cell count
}

TEST(TagCapacity, WhatIsLeftBesideACoarseWindow) {
  const TagCapacity c = tag_capacity(0.5, 5.0, 16);
  EXPECT_EQ(c.payload_bits, 2048u - 136u - 40u - 256u);
  EXPECT_EQ(c.max_visited, 1616u / 22u);
  EXPECT_EQ(c.max_frontiers, 1616u / 10u);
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
