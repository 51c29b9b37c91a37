// TagIndex against a linear scan.
#include "rfidslam/sim/tag_index.hpp"

#include <gtest/gtest.h>

#include <random>

namespace rfidslam::sim {
namespace {

TEST(TagIndex, MatchesBruteForce) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-5.0, 25.0);  // some points outside the box
  TagIndex index(Vec2(0, 0), Vec2(20, 20), 1.5);
  std::vector<Vec2> points;
  for (int i = 0; i < 2000; ++i) {
    points.emplace_back(u(rng), u(rng));
    EXPECT_EQ(index.insert(points.back()), static_cast<std::uint32_t>(i));
  }
  std::uniform_real_distribution<double> r(0.0, 6.0);
  for (int q = 0; q < 200; ++q) {
    const Vec2 p(u(rng), u(rng));
    const double radius = r(rng);
    std::vector<std::uint32_t> expected;
    for (std::uint32_t i = 0; i < points.size(); ++i) {
      if ((points[i] - p).norm() <= radius) expected.push_back(i);
    }
    EXPECT_EQ(index.within(p, radius), expected);
  }
}

TEST(TagIndex, RejectsBadBuckets) {
  EXPECT_THROW(TagIndex(Vec2(0, 0), Vec2(1, 1), 0.0), std::invalid_argument);
  EXPECT_THROW(TagIndex(Vec2(0, 0), Vec2(-1, 1), 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace rfidslam::sim
