// Algorithms 1 and 2 on hand-made cases, and the bucketing of V_r.
#include "rfidslam/explore/tag_memory.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/explore/tag_codec.hpp"

namespace rfidslam::explore {
namespace {

const MapLimits kArea(0.1, Vec2::Zero(), 200, 200);  // 20 m x 20 m
const TagMemoryConfig kConfig{.resolution_m = 0.5, .epsilon_m = 3.0, .coarse_cells = 0};

TEST(RobotMemory, KeepsTheLatestStampPerBucketAndRobot) {
  RobotMemory memory(RobotId{0}, kArea, kConfig);
  memory.add_visited(Vec2(1.1, 1.1), 5.0, RobotId{0});
  memory.add_visited(Vec2(1.2, 1.3), 9.0, RobotId{0});  // same bucket
  memory.add_visited(Vec2(1.2, 1.3), 2.0, RobotId{0});  // older: ignored
  memory.add_visited(Vec2(1.2, 1.3), 3.0, RobotId{1});  // other robot: own entry
  memory.add_visited(Vec2(-5.0, 1.0), 3.0, RobotId{1});  // outside the area: ignored
  EXPECT_EQ(memory.visited_count(), 2u);
  const auto near = memory.visited_within(Vec2(1.0, 1.0), 1.0);
  ASSERT_EQ(near.size(), 2u);
  for (const VisitedLocation& l : near) {
    EXPECT_DOUBLE_EQ(l.t_s, l.robot.value == 0 ? 9.0 : 3.0);
    EXPECT_EQ(l.position, Vec2(1.25, 1.25));  // bucket centre
  }
  int others = 0;
  memory.for_each_other_visited(Vec2(1.0, 1.0), 1.0, [&](const VisitedLocation&) { ++others; });
  EXPECT_EQ(others, 1);
}

TEST(Algorithm1, RobotLearnsTagLocationsAndTagGetsRobotLocationsWithinEpsilon) {
  RobotMemory memory(RobotId{2}, kArea, kConfig);
  const Vec2 tag_position(10.0, 10.0);
  memory.add_visited(Vec2(11.25, 10.25), 20.0, RobotId{2});  // 1.25 m from the tag
  memory.add_visited(Vec2(16.25, 10.25), 21.0, RobotId{2});  // 6.25 m: beyond epsilon
  TagContent tag;
  tag.visited.push_back({Vec2(-2.0, 0.0), 7.0, RobotId{1}});  // robot 1 was 2 m west
  sync_visited(memory, tag, tag_position);

  // V_r gained robot 1's location as an absolute position.
  const auto learnt = memory.visited_within(Vec2(8.0, 10.0), 0.5);
  ASSERT_EQ(learnt.size(), 1u);
  EXPECT_EQ(learnt[0].robot, RobotId{1});
  EXPECT_DOUBLE_EQ(learnt[0].t_s, 7.0);
  // V_tag: both locations within epsilon, relative to the tag; not the far one.
  ASSERT_EQ(tag.visited.size(), 2u);
  bool own = false, other = false;
  for (const TagVisited& v : tag.visited) {
    EXPECT_LT(v.offset_m.norm(), kConfig.epsilon_m);
    own = own || (v.robot == RobotId{2} && (v.offset_m - Vec2(1.25, 0.25)).norm() < 1e-9);
    other = other || (v.robot == RobotId{1} && (v.offset_m - Vec2(-1.75, 0.25)).norm() < 1e-9);
  }
  EXPECT_TRUE(own);
  EXPECT_TRUE(other);
}

TEST(Algorithm2, ClosedTagFrontiersAreRemovedOpenOnesLearntAndOwnOnesAdded) {
  RobotMemory memory(RobotId{0}, kArea, kConfig);
  const Vec2 tag_position(5.0, 5.0);
  TagContent tag;
  tag.frontiers = {Vec2(1.0, 0.0), Vec2(-1.0, 0.0)};
  // The robot has explored everything west of the tag.
  auto is_open = [&](const Vec2& p) { return p.x() > tag_position.x(); };
  const std::vector<Vec2> own = {Vec2(5.0, 7.0), Vec2(5.1, 7.1) /* same bucket */,
                                 Vec2(5.0, 9.0) /* beyond epsilon */};
  sync_frontiers(memory, tag, tag_position, is_open, own);

  ASSERT_EQ(tag.frontiers.size(), 2u);
  EXPECT_EQ(tag.frontiers[0], Vec2(1.0, 0.0));  // kept: still open
  EXPECT_EQ(tag.frontiers[1], Vec2(0.0, 2.0));  // own frontier, relative
  EXPECT_EQ(memory.other_frontier_count(), 1u);
  EXPECT_TRUE(memory.near_other_frontier(Vec2(6.0, 5.0), 0.5));
  EXPECT_FALSE(memory.near_other_frontier(Vec2(4.0, 5.0), 0.5));

  // Once the robot explored it, F_o forgets it.
  memory.remove_other_frontiers_if([](const Vec2&) { return true; });
  EXPECT_EQ(memory.other_frontier_count(), 0u);
  EXPECT_FALSE(memory.near_other_frontier(Vec2(6.0, 5.0), 0.5));
}

TEST(Algorithm2, LearntFrontiersOfOtherRobotsPropagateToTheNextTag) {
  RobotMemory memory(RobotId{0}, kArea, kConfig);
  TagContent first;
  first.frontiers = {Vec2(2.0, 0.0)};
  sync_frontiers(memory, first, Vec2(5.0, 5.0), [](const Vec2&) { return true; }, {});
  TagContent second;  // 3 m east of the first tag: the learnt cell (7, 5) is 1 m away
  sync_frontiers(memory, second, Vec2(8.0, 5.0), [](const Vec2&) { return true; }, {});
  ASSERT_EQ(second.frontiers.size(), 1u);
  EXPECT_NEAR((second.frontiers[0] - Vec2(-0.75, 0.25)).norm(), 0.0, 1e-9);  // bucket centre
}

// The coarse map (layout version 2): a 4 x 4 window of 1 m cells on the shared lattice.
const TagMemoryConfig kCoarse{.resolution_m = 0.5, .epsilon_m = 3.0, .coarse_cells = 4,
                              .coarse_cell_m = 1.0};

TEST(CoarseMap, WriterPutsItsExploredCellsIntoTheWindowAroundTheTag) {
  RobotMemory writer(RobotId{0}, kArea, kCoarse);
  const Vec2 tag_position(5.3, 5.6);  // lattice cell (5, 5): window cells 3..6
  TagContent tag;
  std::vector<CellIndex> asked;
  sync_coarse(writer, tag, tag_position, [&](const CellIndex& c) {
    asked.push_back(c);
    return c.x == 3;  // its map: the column x in [3, 4) explored
  });
  EXPECT_EQ(asked.size(), 16u);
  const CoarseWindow& w = tag.coarse;
  ASSERT_EQ(w.cells, 4);
  EXPECT_DOUBLE_EQ(w.cell_m, 1.0);
  EXPECT_NEAR((w.corner_m - Vec2(-2.3, -2.6)).norm(), 0.0, 1e-9);
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 4; ++x) EXPECT_EQ(w.explored[static_cast<std::size_t>(y * 4 + x)], x == 0 ? 1 : 0);
  }
  EXPECT_EQ(writer.explored_count(), 0u) << "a blank tag tells it nothing";
  // Its own cells read back are not others' (one robot alone learns nothing from its tags).
  sync_coarse(writer, tag, tag_position, [](const CellIndex&) { return false; });
  EXPECT_EQ(writer.explored_count(), 0u);
  EXPECT_FALSE(writer.explored_by_others(CellIndex{3, 4}));
  EXPECT_EQ(tag.coarse.explored[4], 0) << "no longer explored in its map, not written again";
}

TEST(CoarseMap, ReaderLearnsTheWindowThroughTheCodecAndPassesItOn) {
  RobotMemory writer(RobotId{0}, kArea, kCoarse);
  TagContent tag;
  const Vec2 first(5.3, 5.6);
  sync_coarse(writer, tag, first, [](const CellIndex& c) { return c.x == 3; });
  const TagCodecConfig codec{.resolution_m = 0.5, .epsilon_m = 3.0};
  const DecodeResult read = decode_tag(encode_tag(tag, codec).bytes, codec);
  ASSERT_EQ(read.status, DecodeStatus::kOk);

  RobotMemory reader(RobotId{1}, kArea, kCoarse);
  TagContent content = *read.content;
  sync_coarse(reader, content, first, [](const CellIndex& c) { return c.x == 6 && c.y == 6; });
  EXPECT_EQ(reader.explored_count(), 4u);
  for (int y = 3; y <= 6; ++y) {
    EXPECT_TRUE(reader.explored_by_others(CellIndex{3, y}));
    EXPECT_TRUE(reader.explored_by_others(Vec2(3.5, y + 0.5)));
    EXPECT_FALSE(reader.explored_by_others(CellIndex{4, y}));
  }
  // The tag now holds both robots' cells (an OR).
  EXPECT_EQ(std::count(content.coarse.explored.begin(), content.coarse.explored.end(), 1), 5);
  EXPECT_EQ(content.coarse.explored[3 * 4 + 3], 1);

  // A second tag 1 m further west: its window (cells 2..5) gets the learnt column at x = 1.
  TagContent second;
  sync_coarse(reader, second, Vec2(4.5, 5.0), [](const CellIndex&) { return false; });
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 4; ++x) {
      EXPECT_EQ(second.coarse.explored[static_cast<std::size_t>(y * 4 + x)], x == 1 ? 1 : 0);
    }
  }
}

TEST(CoarseMap, LargerCellsMarkOnlyTheLatticeCellsInsideThem) {
  RobotMemory reader(RobotId{1}, kArea, kCoarse);
  TagContent tag;
  tag.coarse = CoarseWindow{2.0, 1, Vec2(-0.5, -0.5), {1}};  // covers [10, 12] x [10, 12]
  sync_coarse(reader, tag, Vec2(10.5, 10.5), [](const CellIndex&) { return false; });
  EXPECT_EQ(reader.explored_count(), 4u);
  EXPECT_TRUE(reader.explored_by_others(CellIndex{11, 11}));

  RobotMemory shifted(RobotId{1}, kArea, kCoarse);
  TagContent half;
  half.coarse = CoarseWindow{2.0, 1, Vec2(-1.0, -0.5), {1}};  // [9.5, 11.5] x [10, 12]
  sync_coarse(shifted, half, Vec2(10.5, 10.5), [](const CellIndex&) { return false; });
  EXPECT_EQ(shifted.explored_count(), 2u) << "only x in [10, 11] lies wholly inside";
  EXPECT_TRUE(shifted.explored_by_others(CellIndex{10, 11}));
  EXPECT_FALSE(shifted.explored_by_others(CellIndex{9, 11}));
  EXPECT_FALSE(shifted.explored_by_others(CellIndex{11, 11}));
}

TEST(CoarseMap, ExploredAroundNeedsTheNeighboursCellsToo) {
  RobotMemory memory(RobotId{0}, kArea, kCoarse);
  TagContent tag;
  tag.coarse = CoarseWindow{1.0, 2, Vec2(-1.0, -1.0), {1, 1, 0, 0}};  // (4,4) and (5,4)
  sync_coarse(memory, tag, Vec2(5.0, 5.0), [](const CellIndex&) { return false; });
  EXPECT_TRUE(memory.explored_around(Vec2(5.0, 4.5), 0.2));   // inside both
  EXPECT_FALSE(memory.explored_around(Vec2(5.0, 4.9), 0.2));  // 0.2 m north is cell (5, 5)
  EXPECT_FALSE(memory.explored_around(Vec2(4.1, 4.5), 0.2));  // 0.2 m west is cell (3, 4)
}

TEST(CoarseMap, NothingHappensWithoutACoarseMap) {
  RobotMemory memory(RobotId{0}, kArea, kConfig);
  TagContent tag;
  tag.coarse = CoarseWindow{1.0, 1, Vec2(-0.5, -0.5), {1}};
  sync_coarse(memory, tag, Vec2(5.0, 5.0), [](const CellIndex&) { return true; });
  EXPECT_EQ(memory.explored_count(), 0u);
  EXPECT_EQ(tag.coarse.cells, 1) << "the window is left as it was";
  EXPECT_FALSE(memory.explored_by_others(Vec2(5.0, 5.0)));
}

TEST(TagMemoryConfig, RejectsBadCoarseWindows) {
  EXPECT_THROW((TagMemoryConfig{.coarse_cells = 33}.validate()), ConfigError);
  EXPECT_THROW((TagMemoryConfig{.coarse_cells = 16, .coarse_cell_m = 1.55}.validate()), ConfigError);
  EXPECT_THROW((TagMemoryConfig{.coarse_cells = 32, .coarse_cell_m = 2.0}.validate()), ConfigError);
  EXPECT_NO_THROW((TagMemoryConfig{.coarse_cells = 16, .coarse_cell_m = 1.5}.validate()));
}

TEST(TagMemoryConfig, RejectsEpsilonBelowResolution) {
  EXPECT_THROW((TagMemoryConfig{.resolution_m = 1.0, .epsilon_m = 0.5}.validate()), ConfigError);
  EXPECT_THROW((TagMemoryConfig{.resolution_m = 0.0}.validate()), ConfigError);
}

}  // namespace
}  // namespace rfidslam::explore

namespace rfidslam::explore {
namespace {

// Kleiner's F_o holds frontier cells originating from *other* robots: a robot reading back its
// own cells (through the codec, which snaps them to the tag's grid) learns nothing.
TEST(Algorithm2, OwnFrontiersReadBackAreNotFrontiersOfOtherRobots) {
  const Vec2 tag_position(5.13, 4.87);  // off the memory grid
  const std::vector<Vec2> own = {Vec2(6.02, 5.31), Vec2(3.77, 4.12), Vec2(5.4, 7.05)};
  const TagCodecConfig codec{.resolution_m = kConfig.resolution_m, .epsilon_m = kConfig.epsilon_m};
  auto open = [](const Vec2&) { return true; };

  RobotMemory writer(RobotId{0}, kArea, kConfig);
  TagContent blank;
  sync_frontiers(writer, blank, tag_position, open, own);
  ASSERT_EQ(blank.frontiers.size(), 3u);
  const EncodeResult image = encode_tag(blank, codec);
  const DecodeResult read = decode_tag(image.bytes, codec);
  ASSERT_EQ(read.status, DecodeStatus::kOk);

  TagContent again = *read.content;
  sync_frontiers(writer, again, tag_position, open, {});
  EXPECT_EQ(writer.other_frontier_count(), 0u) << "its own cells came back";
  EXPECT_EQ(again.frontiers.size(), 3u) << "still open: they stay on the tag";

  RobotMemory other(RobotId{1}, kArea, kConfig);
  TagContent seen = *read.content;
  sync_frontiers(other, seen, tag_position, open, {});
  EXPECT_EQ(other.other_frontier_count(), 3u) << "for robot 1 they are robot 0's frontiers";
}

}  // namespace
}  // namespace rfidslam::explore
