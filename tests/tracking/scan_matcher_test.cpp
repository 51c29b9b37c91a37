#include "rfidslam/tracking/scan_matcher.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdio>
#include <random>

#include "rfidslam/core/errors.hpp"
#include "synthetic_world.hpp"
#include "test_support.hpp"

namespace rfidslam::tracking {
namespace {

using testing::make_scan;
using testing::test_room;

std::vector<Vec2> points_of(const LaserScan& scan, const RobotDescription& robot,
                            const ScanMatcherConfig& config) {
  return scan_points(scan, robot.T_robot_laser, config).points;
}

TEST(ScanPoints, CountsFarBeamsAndRejectsNaN) {
  LaserScan scan{.angle_min_rad = -0.5, .angle_increment_rad = 0.25, .range_max_m = 4.0,
                 .ranges_m = {1.0f, 4.0f, 5.0f, 2.0f, 0.01f}};
  const ScanMatcherConfig config{.point_spacing_m = 0.001};
  const ScanPoints p = scan_points(scan, Pose2(), config);
  EXPECT_EQ(p.beams, 5u);
  EXPECT_EQ(p.far_beams, 2u);   // at and beyond max range
  EXPECT_EQ(p.points.size(), 2u);  // 0.01 m is below min range
  EXPECT_NEAR(p.points[0].x(), std::cos(-0.5), 1e-6);
  scan.ranges_m[3] = std::nanf("");
  try {
    scan_points(scan, Pose2(), config);
    FAIL() << "NaN accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("beam 3: range is NaN"), std::string::npos) << e.what();
  }
  // Clipping the sensor to 1.5 m makes the 2 m beam far too.
  EXPECT_EQ(scan_points(LaserScan{.angle_min_rad = 0, .angle_increment_rad = 0.1, .range_max_m = 4,
                                  .ranges_m = {1.0f, 2.0f}},
                        Pose2(), ScanMatcherConfig{.max_range_m = 1.5})
                .far_beams,
            1u);
}

TEST(LikelihoodField, GradientMatchesFiniteDifferences) {
  const std::vector<Vec2> pts{{0.0, 0.0}, {0.3, 0.1}, {0.5, -0.2}};
  const LikelihoodField field(pts, 0.05, 0.08, 0.5, 4);
  EXPECT_GT(field.interpolate(Vec2(0.0, 0.0)), 0.8);
  EXPECT_EQ(field.interpolate(Vec2(3.0, 3.0)), 0.0);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-0.2, 0.6);
  for (int i = 0; i < 200; ++i) {
    // Stay off cell-centre lines, where bilinear interpolation has a kink.
    const Vec2 p(u(rng), u(rng));
    Vec2 g;
    field.interpolate(p, &g);
    const double h = 1e-6;
    const double gx = (field.interpolate(p + Vec2(h, 0)) - field.interpolate(p - Vec2(h, 0))) / (2 * h);
    const double gy = (field.interpolate(p + Vec2(0, h)) - field.interpolate(p - Vec2(0, h))) / (2 * h);
    EXPECT_NEAR(g.x(), gx, 1e-3);
    EXPECT_NEAR(g.y(), gy, 1e-3);
  }
}

TEST(LikelihoodField, CoarseCellBoundsItsFineCells) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec2> pts;
  for (int i = 0; i < 50; ++i) pts.emplace_back(u(rng), u(rng));
  const LikelihoodField field(pts, 0.05, 0.06, 0.3, 4);
  const int w = field.limits().width();
  const int h = field.limits().height();
  for (int y = -5; y < h + 2; y += 3) {
    for (int x = -5; x < w + 2; x += 3) {
      float m = 0.0f;
      for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) m = std::max(m, field.cell(x + i, y + j));
      }
      EXPECT_EQ(field.coarse_cell(x, y), m) << x << "," << y;
    }
  }
}

TEST(CorrelativeSearch, BranchAndBoundFindsTheBruteForceOptimum) {
  const RobotDescription robot = testing::test_robot();
  const ScanMatcherConfig config{.search_linear_m = 0.3, .search_angular_rad = deg_to_rad(8.0)};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> x(-3.5, -0.5), y(-2.0, 2.0), yaw(-kPi, kPi), off(-0.25, 0.25);
  for (int trial = 0; trial < 8; ++trial) {
    const Pose2 truth(x(rng), y(rng), yaw(rng));
    ScanMatcher matcher(config);
    matcher.insert(points_of(make_scan(test_room(), truth, robot.T_robot_laser), robot, config), truth);
    const Pose2 moved = truth * Pose2(0.1, 0.05, 0.05);
    const std::vector<Vec2> pts = points_of(make_scan(test_room(), moved, robot.T_robot_laser), robot, config);
    const Pose2 guess(moved.x() + off(rng), moved.y() + off(rng), moved.yaw() + 0.3 * off(rng));
    const std::vector<Vec2> map = matcher.map_points();
    const LikelihoodField field(map, config.resolution_m, config.likelihood_sigma_m, 1.0, config.coarse_factor);
    const auto [bb_pose, bb_score] = correlative_search(field, pts, guess, config);
    const auto [bf_pose, bf_score] = correlative_search_brute_force(field, pts, guess, config);
    EXPECT_NEAR(bb_score, bf_score, 1e-12) << "trial " << trial;
    EXPECT_POSE_NEAR(bb_pose, bf_pose, 0.08);
  }
}

// The matcher recovers offsets up to +-0.3 m and +-10 deg between the prediction and truth.
TEST(ScanMatcher, RecoversKnownOffsets) {
  const RobotDescription robot = testing::test_robot();
  const ScanMatcherConfig config{.search_linear_m = 0.35, .search_angular_rad = deg_to_rad(11.0)};
  std::mt19937_64 rng(4);
  const std::vector<Pose2> places{{-3.0, 0.0, 0.2}, {-1.0, -1.5, 1.6}, {3.5, -1.5, 2.8}, {0.0, 2.0, -0.7}};
  int trials = 0;
  for (const Pose2& place : places) {
    ScanMatcher matcher(config);
    matcher.insert(points_of(make_scan(test_room(), place, robot.T_robot_laser, 682, 4.0, 0.01, &rng), robot, config), place);
    for (const Vec3& offset : {Vec3(0.3, 0.0, 0.0), Vec3(-0.3, 0.3, 0.0), Vec3(0.0, -0.3, deg_to_rad(10.0)),
                              Vec3(0.3, 0.3, deg_to_rad(-10.0)), Vec3(-0.2, -0.3, deg_to_rad(7.0))}) {
      const Pose2 truth = place * Pose2(0.2, 0.05, 0.03);  // the robot moved a bit
      const LaserScan scan = make_scan(test_room(), truth, robot.T_robot_laser, 682, 4.0, 0.01, &rng);
      const Pose2 guess(truth.x() + offset.x(), truth.y() + offset.y(), truth.yaw() + offset.z());
      const std::optional<ScanMatch> m = matcher.match(points_of(scan, robot, config), guess);
      ASSERT_TRUE(m.has_value()) << "offset " << offset.transpose();
      EXPECT_NEAR(m->pose.pose.x(), truth.x(), 0.035) << "offset " << offset.transpose();
      EXPECT_NEAR(m->pose.pose.y(), truth.y(), 0.035) << "offset " << offset.transpose();
      EXPECT_NEAR(wrap_angle(m->pose.pose.yaw() - truth.yaw()), 0.0, deg_to_rad(0.5));
      EXPECT_GT(m->score, 0.6);
      ++trials;
    }
  }
  EXPECT_EQ(trials, 20);
}

// A prior that claims far too little uncertainty narrows the window to +-0.1 m / +-1.5 deg, but
// the window widens while the best pose lies on its edge: the same offsets are still recovered.
TEST(ScanMatcher, NarrowWindowFromThePriorWidensWhenTheBestPoseIsOnItsEdge) {
  const RobotDescription robot = testing::test_robot();
  const ScanMatcherConfig config{.search_linear_m = 0.35, .search_angular_rad = deg_to_rad(11.0)};
  std::mt19937_64 rng(5);
  const Cov3 tiny = Cov3(Vec3(1e-6, 1e-6, 1e-8).asDiagonal());
  const Pose2 place(-1.0, -1.5, 1.6);
  ScanMatcher matcher(config);
  matcher.insert(points_of(make_scan(test_room(), place, robot.T_robot_laser, 682, 4.0, 0.01, &rng), robot, config), place);
  const Pose2 truth = place * Pose2(0.2, 0.05, 0.03);
  const std::vector<Vec2> points =
      points_of(make_scan(test_room(), truth, robot.T_robot_laser, 682, 4.0, 0.01, &rng), robot, config);
  for (const Vec3& offset : {Vec3(0.3, 0.0, 0.0), Vec3(0.0, -0.3, deg_to_rad(10.0)),
                            Vec3(0.3, 0.3, deg_to_rad(-10.0))}) {
    const Pose2 guess(truth.x() + offset.x(), truth.y() + offset.y(), truth.yaw() + offset.z());
    const std::optional<ScanMatch> m = matcher.match(points, guess, &tiny);
    ASSERT_TRUE(m.has_value()) << "offset " << offset.transpose();
    EXPECT_NEAR(m->pose.pose.x(), truth.x(), 0.035) << "offset " << offset.transpose();
    EXPECT_NEAR(m->pose.pose.y(), truth.y(), 0.035) << "offset " << offset.transpose();
    EXPECT_NEAR(wrap_angle(m->pose.pose.yaw() - truth.yaw()), 0.0, deg_to_rad(0.5));
  }
  // Near the truth, the narrow window is as good as the full one (both within the lattice
  // step of the truth; their lattices differ, so their refinements may start apart).
  const Pose2 near = truth * Pose2(0.02, -0.01, 0.005);
  for (const Cov3* prior : {&tiny, static_cast<const Cov3*>(nullptr)}) {
    const std::optional<ScanMatch> m = matcher.match(points, near, prior);
    ASSERT_TRUE(m.has_value());
    EXPECT_LT((m->pose.pose.translation() - truth.translation()).norm(), 0.035);
    EXPECT_NEAR(wrap_angle(m->pose.pose.yaw() - truth.yaw()), 0.0, deg_to_rad(0.5));
  }
}

// Along a corridor the scan says little about x: the match's x variance is far larger there
// than in a room with walls in every direction.
TEST(ScanMatcher, CovarianceShowsTheCorridorAmbiguity) {
  const RobotDescription robot = testing::test_robot();
  // Without the floors, so that the Hessian's part is compared.
  const ScanMatcherConfig config{.min_sigma_xy_m = 0.0, .min_sigma_yaw_rad = 0.0};
  const auto x_variance = [&](const std::vector<testing::Segment>& walls, const Pose2& place) {
    ScanMatcher matcher(config);
    matcher.insert(points_of(make_scan(walls, place, robot.T_robot_laser), robot, config), place);
    const Pose2 truth = place * Pose2(0.1, 0.0, 0.0);
    const std::optional<ScanMatch> m = matcher.match(
        points_of(make_scan(walls, truth, robot.T_robot_laser), robot, config), truth * Pose2(0.02, 0.03, 0.01));
    EXPECT_TRUE(m.has_value());
    if (m) {
      EXPECT_NEAR(m->pose.pose.y(), truth.y(), 0.03);
    }
    return m ? m->pose.cov(0, 0) : 0.0;
  };
  const double corridor = x_variance(testing::test_corridor(), Pose2(0.0, 0.2, 0.0));
  const double room = x_variance(test_room(), Pose2(-3.0, 0.0, 0.0));
  EXPECT_GT(corridor, 3.0 * room);
}

// Olson's covariance over the search lattice, against closed forms: with no information every
// lattice pose is equally likely, so each axis is uniform over its 2n + 1 nodes (variance
// step^2 n (n + 1) / 3); with the scan's information, a corridor leaves several x nodes
// likely and pins y and yaw to one, a room pins all three.
TEST(LatticeCovariance, IsUniformWithoutInformationAndLongAlongACorridorOnly) {
  const RobotDescription robot = testing::test_robot();
  const ScanMatcherConfig config{.search_linear_m = 0.2, .search_angular_rad = deg_to_rad(3.0)};
  const auto lattice = [&](const std::vector<testing::Segment>& walls, const Pose2& place,
                           double information) {
    const std::vector<Vec2> map =
        points_of(make_scan(walls, place, robot.T_robot_laser), robot, config);
    std::vector<Vec2> world;
    for (const Vec2& p : map) world.push_back(place.act(p));
    const LikelihoodField field(world, config.resolution_m, config.likelihood_sigma_m, 1.0, 4);
    // The matched points within 3 m of the 4 m laser (the margin the tracker keeps): at every
    // lattice pose they lie on the map, which reaches 4 m around the keyframe.
    const Pose2 truth = place * Pose2(0.1, 0.0, 0.0);
    const std::vector<Vec2> near = scan_points(make_scan(walls, truth, robot.T_robot_laser),
                                               robot.T_robot_laser, config)
                                       .points_within(3.0, robot.T_robot_laser);
    return lattice_covariance(field, near, truth, config, information);
  };
  const Pose2 corridor_place(0.0, 0.2, 0.0);
  const Cov3 flat = lattice(testing::test_corridor(), corridor_place, 0.0);
  const double linear = 0.05 * 0.05 * 4.0 * 5.0 / 3.0;  // 4 cells of 5 cm each side
  EXPECT_NEAR(flat(0, 0), linear, 1e-9);
  EXPECT_NEAR(flat(1, 1), linear, 1e-9);
  EXPECT_NEAR(flat(0, 1), 0.0, 1e-9);
  // The yaw lattice has n steps of 3 deg / n each side (n from the scan's extent), so its
  // variance is (3 deg)^2 (n + 1) / (3 n): n must come out a whole number.
  const double n_yaw = 1.0 / (3.0 * flat(2, 2) / (deg_to_rad(3.0) * deg_to_rad(3.0)) - 1.0);
  EXPECT_NEAR(n_yaw, std::round(n_yaw), 1e-6);
  EXPECT_GE(n_yaw, 3.0);
  const Cov3 corridor = lattice(testing::test_corridor(), corridor_place, 200.0);
  EXPECT_GT(corridor(0, 0), 0.02 * 0.02);  // along: several lattice nodes stay likely
  EXPECT_LT(corridor(1, 1), 1e-6);          // across: one node
  EXPECT_LT(corridor(2, 2), 1e-8);
  const Cov3 room = lattice(test_room(), Pose2(-3.0, 0.0, 0.0), 200.0);
  EXPECT_LT(room(0, 0), 1e-6);
  EXPECT_LT(room(1, 1), 1e-6);
  EXPECT_LT(room(2, 2), 1e-8);
}

// The cover against closed forms: axis-aligned, the larger variance per axis; for a = I, b's
// eigenvalues below 1 raised to 1 along b's own axes.
TEST(Covering, IsTheLargerInEveryDirection) {
  const Cov3 a = Vec3(1.0, 4.0, 9.0).asDiagonal();
  const Cov3 b = Vec3(2.0, 1.0, 9.0).asDiagonal();
  EXPECT_LT((covering(a, b) - Cov3(Vec3(2.0, 4.0, 9.0).asDiagonal())).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((covering(b, a) - covering(a, b)).cwiseAbs().maxCoeff(), 1e-12);
  Mat3 R = Mat3::Identity();
  R.topLeftCorner<2, 2>() = Pose2(0.0, 0.0, 0.6).rotation();
  const Cov3 rotated = R * Vec3(4.0, 0.25, 0.5).asDiagonal() * R.transpose();
  const Cov3 expected = R * Vec3(4.0, 1.0, 1.0).asDiagonal() * R.transpose();
  EXPECT_LT((covering(Cov3::Identity(), rotated) - expected).cwiseAbs().maxCoeff(), 1e-12);
}

// With cover_with_lattice the match's covariance is at least the Hessian's and the lattice's in
// every direction (both plus the floors), and without it exactly the Hessian's plus the floors.
TEST(ScanMatcher, CovarianceCoversTheHessiansAndTheLattices) {
  const RobotDescription robot = testing::test_robot();
  const Pose2 place(0.0, 0.2, 0.0);
  const Pose2 truth = place * Pose2(0.1, 0.0, 0.0);
  const auto match = [&](bool cover) {
    const ScanMatcherConfig config{.cover_with_lattice = cover};
    ScanMatcher matcher(config);
    const std::vector<testing::Segment> walls = testing::test_corridor();
    matcher.insert(points_of(make_scan(walls, place, robot.T_robot_laser), robot, config), place);
    const std::optional<ScanMatch> m = matcher.match(
        points_of(make_scan(walls, truth, robot.T_robot_laser), robot, config), truth * Pose2(0.02, 0.03, 0.01));
    EXPECT_TRUE(m.has_value());
    return m.value_or(ScanMatch{});
  };
  const ScanMatcherConfig defaults;
  const Cov3 floors = Vec3(defaults.min_sigma_xy_m * defaults.min_sigma_xy_m,
                           defaults.min_sigma_xy_m * defaults.min_sigma_xy_m,
                           defaults.min_sigma_yaw_rad * defaults.min_sigma_yaw_rad).asDiagonal();
  const auto smallest_eigenvalue = [](const Cov3& c) {
    return Eigen::SelfAdjointEigenSolver<Mat3>(c).eigenvalues().minCoeff();
  };
  const ScanMatch covered = match(true);
  const double tolerance = 1e-9 * covered.pose.cov.norm();
  EXPECT_GT(covered.lattice_cov(0, 0), 10.0 * covered.lattice_cov(1, 1));  // x open along it
  EXPECT_GE(smallest_eigenvalue(covered.pose.cov - covered.hessian_cov - floors), -tolerance);
  EXPECT_GE(smallest_eigenvalue(covered.pose.cov - covered.lattice_cov - floors), -tolerance);
  const ScanMatch hessian = match(false);
  EXPECT_LT((hessian.pose.cov - hessian.hessian_cov - floors).cwiseAbs().maxCoeff(),
            1e-9 * hessian.pose.cov.norm());
  EXPECT_EQ(hessian.lattice_cov, Cov3::Zero());
}

// Normals are perpendicular to the surface and turned towards the robot; a point without a
// neighbour within 0.15 m in scan order has none.
TEST(SurfaceNormals, FaceTheRobotAndAreUnknownForAnIsolatedPoint) {
  std::vector<Vec2> points;
  for (int i = -20; i <= 20; ++i) points.emplace_back(2.0, 0.02 * i);      // a wall ahead
  points.emplace_back(-1.0, 3.0);                                          // alone
  for (int i = 0; i <= 20; ++i) points.emplace_back(-0.02 * i - 1.0, -1.0);  // a wall on the right
  const std::vector<double> n = surface_normals(points);
  ASSERT_EQ(n.size(), points.size());
  for (std::size_t i = 0; i < 41; ++i) {
    EXPECT_NEAR(std::abs(wrap_angle(n[i] - kPi)), 0.0, 1e-9) << i;
  }
  EXPECT_TRUE(std::isnan(n[41]));
  for (std::size_t i = 42; i < n.size(); ++i) {
    EXPECT_NEAR(wrap_angle(n[i] - kPi / 2.0), 0.0, 1e-9) << i;
  }
}

TEST(NormalSectors, MatchWithinTheLimitAndNeverOpposite) {
  EXPECT_EQ(normal_sector_bit(-kPi + 0.01), 1u);
  EXPECT_EQ(normal_sector_bit(kPi - 0.01), 1u << 7);
  EXPECT_EQ(compatible_normal_sectors(0.1, 4), LikelihoodField::kAllNormalSectors);
  EXPECT_EQ(normal_sector_bit(0.1 + 6.0 * kPi), normal_sector_bit(0.1));
  EXPECT_THROW(normal_sector_bit(std::nan("")), std::invalid_argument);
  EXPECT_THROW(LikelihoodField({{0.0, 0.0}, {1.0, 0.0}}, 0.05, 0.05, 0.3, 4, {1}),
               std::invalid_argument);
  EXPECT_EQ(normal_sectors_apart(ScanMatcherConfig{}), 4);  // off by default
  EXPECT_EQ(normal_sectors_apart(ScanMatcherConfig{.normal_angle_limit_rad = kPi / 2.0}), 2);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int trial = 0; trial < 2000; ++trial) {
    const double a = angle(rng);
    const double b = angle(rng);
    const double apart = std::abs(wrap_angle(a - b));
    const bool match = (compatible_normal_sectors(a, 2) & normal_sector_bit(b)) != 0;
    if (apart < deg_to_rad(90.0)) {
      EXPECT_TRUE(match) << a << " " << b;
    }
    if (apart >= deg_to_rad(135.0)) {
      EXPECT_FALSE(match) << a << " " << b;
    }
    EXPECT_EQ(match, (compatible_normal_sectors(b, 2) & normal_sector_bit(a)) != 0);
  }
}

// A robot that came through a door in a 16 cm thick wall sees the wall's back face behind it;
// the map, built from keyframes before the door, holds the front face only. Along the corridor
// beyond the door, the back face and two pillars' edges fix the position; without normals the
// back face fits the front face and pulls the match back. With normals it matches nothing, and
// the pillars keep the match at the truth.
TEST(ScanMatcher, TheBackOfAWallDoesNotFitItsFrontFace) {
  const RobotDescription robot = testing::test_robot();
  std::vector<testing::Segment> walls;
  for (const double side : {-1.0, 1.0}) {
    walls.push_back({{0.0, side * 0.45}, {0.0, side * 3.0}});     // front face (room side)
    walls.push_back({{-0.16, side * 0.45}, {-0.16, side * 1.3}});  // back face (corridor side)
    walls.push_back({{0.0, side * 0.45}, {-0.16, side * 0.45}});   // the door's jamb
    walls.push_back({{-0.16, side * 1.3}, {-8.0, side * 1.3}});    // the corridor's wall
    walls.push_back({{-2.0, side * 1.3}, {-2.0, side * 1.1}});     // a pillar's edge in it
    walls.push_back({{0.0, side * 3.0}, {4.0, side * 3.0}});       // the room's walls
  }
  walls.push_back({{4.0, -3.0}, {4.0, 3.0}});
  const Pose2 truth(-0.24, 0.0, kPi);  // 8 cm past the back face, driving along -x
  const auto error_along = [&](double limit_rad) {
    const ScanMatcherConfig config{.normal_angle_limit_rad = limit_rad};
    ScanMatcher matcher(config);
    for (double x = 1.5; x > 0.1; x -= 0.25) {
      const Pose2 keyframe(x, 0.0, kPi);
      matcher.insert(points_of(make_scan(walls, keyframe, robot.T_robot_laser), robot, config),
                     keyframe);
    }
    const std::optional<ScanMatch> m = matcher.match(
        points_of(make_scan(walls, truth, robot.T_robot_laser), robot, config), truth);
    EXPECT_TRUE(m.has_value());
    return m ? m->pose.pose.x() - truth.x() : std::nan("");
  };
  const double without = error_along(kPi);
  const double with = error_along(kPi / 2.0);
  std::printf("match error along the corridor: without normals %+.3f m, with %+.3f m\n", without,
              with);
  EXPECT_GT(without, 0.05);  // behind the truth (+x) by most of the wall's thickness
  EXPECT_LT(std::abs(with), 0.02);
}

TEST(ScanMatcher, RejectsAScanOfAnotherPlace) {
  const RobotDescription robot = testing::test_robot();
  const ScanMatcherConfig config;
  ScanMatcher matcher(config);
  matcher.insert(points_of(make_scan(testing::test_corridor(), Pose2(), robot.T_robot_laser), robot, config), Pose2());
  const std::optional<ScanMatch> m = matcher.match(
      points_of(make_scan(test_room(), Pose2(-4.0, 2.5, 0.0), robot.T_robot_laser), robot, config), Pose2());
  EXPECT_FALSE(m.has_value());
}

TEST(ScanMatcherConfig, ValidateNamesTheField) {
  try {
    ScanMatcherConfig{.resolution_m = -1.0}.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("resolution_m"), std::string::npos);
  }
}

}  // namespace
}  // namespace rfidslam::tracking
