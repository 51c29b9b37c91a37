#include "rfidslam/tracking/slip_detector.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/tracking/tracker.hpp"
#include "synthetic_world.hpp"
#include "test_support.hpp"

namespace rfidslam::tracking {
namespace {

TEST(WheelOdometry, StraightAndTurningStepsHaveClosedForms) {
  const RobotDescription robot = testing::test_robot();
  std::vector<WheelTicks> ticks{{0.0, {0, 0, 0, 0}}, {0.1, {100, 100, 100, 100}},
                                {0.2, {100, 180, 100, 180}}};
  const std::vector<OdometryStep> steps = wheel_odometry_steps(ticks, robot);
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_DOUBLE_EQ(steps[0].d_m, 0.05);
  EXPECT_DOUBLE_EQ(steps[0].alpha_rad, 0.0);
  EXPECT_DOUBLE_EQ(steps[1].d_m, 0.02);
  EXPECT_DOUBLE_EQ(steps[1].alpha_rad, 0.04 / 0.4);
  EXPECT_DOUBLE_EQ(wheel_odometry_steps(ticks, robot, 2.0)[1].alpha_rad, 0.04 / 0.8);
}

TEST(WheelOdometry, TimeGoingBackwardsIsAnError) {
  std::vector<WheelTicks> ticks{{0.0, {}}, {0.2, {}}, {0.1, {}}};
  try {
    wheel_odometry_steps(ticks, testing::test_robot());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("record 2: time goes backwards"), std::string::npos) << e.what();
  }
  EXPECT_THROW(wheel_odometry_steps(ticks, RobotDescription{}), std::invalid_argument);
}

TEST(SlipFeatures, AreThePairwiseWheelVelocityDifferences) {
  const SlipFeatures f = slip_features_from_velocities({1.0, 2.0, 4.0, 8.0});  // FL FR RL RR
  EXPECT_EQ(f, (SlipFeatures{1.0 - 4.0, 2.0 - 8.0, 1.0 - 2.0, 4.0 - 8.0}));
  // Averaged over the window: constant speeds give the speeds' differences.
  std::vector<WheelTicks> ticks;
  for (int i = 0; i <= 20; ++i) {
    ticks.push_back({0.02 * i, {20L * i, 20L * i, 10L * i, 20L * i}});  // rear-left slower
  }
  const std::vector<SlipFeatures> fs = slip_features(ticks, testing::test_robot(), 0.1);
  ASSERT_EQ(fs.size(), 20u);
  EXPECT_NEAR(fs.back()[0], (20.0 - 10.0) / 2000.0 / 0.02, 1e-9);
  EXPECT_NEAR(fs.back()[1], 0.0, 1e-12);
}

TEST(SlipFeatures, TheImuResidualIsTheSideSpeedDifferenceItsTurnDoesNotExplain) {
  // Right side 0.5 m/s, left 0.3 m/s: the wheels say (0.5 - 0.3) / 0.4 = 0.5 rad/s; the IMU
  // turns at 0.2 rad/s (the rest is slip), so B w_imu = 0.08 m/s of the 0.2 m/s difference.
  std::vector<WheelTicks> ticks;
  std::vector<ImuReading> imu;
  for (int i = 0; i <= 20; ++i) {
    const double t = 0.02 * i;
    ticks.push_back({t, {std::lround(2000.0 * 0.3 * t), std::lround(2000.0 * 0.5 * t),
                         std::lround(2000.0 * 0.3 * t), std::lround(2000.0 * 0.5 * t)}});
    // Yaw readings at other times than the ticks, wrapping through +-pi on the way.
    imu.push_back({t + 0.01, wrap_angle(3.1 + 0.2 * (t + 0.01)), 0.0});
  }
  const RobotDescription robot = testing::test_robot();
  const std::vector<SlipFeatures> fs = slip_features(ticks, imu, robot, 0.1);
  ASSERT_EQ(fs.size(), 20u);
  EXPECT_NEAR(fs.back()[4], 0.2 - 0.4 * 0.2, 1e-9);
  EXPECT_NEAR(fs.back()[5], 0.4 * 0.2, 1e-9);
  EXPECT_NEAR(fs.back()[2], -0.2, 1e-9);  // the wheel features are those without the IMU
  // Constant speeds: the long window (0.3 s) says what the short one says.
  for (int k = 0; k < kSlipFeaturesPerWindow; ++k) {
    EXPECT_NEAR(fs.back()[static_cast<std::size_t>(kSlipFeaturesPerWindow + k)], fs.back()[static_cast<std::size_t>(k)], 1e-9) << k;
  }
  const std::vector<SlipFeatures> wheels_only = slip_features(ticks, robot, 0.1);
  for (std::size_t i = 0; i < fs.size(); ++i) {
    EXPECT_TRUE(std::equal(fs[i].begin(), fs[i].begin() + kWheelSlipFeatureCount, wheels_only[i].begin()));
    EXPECT_EQ(wheels_only[i][4], 0.0);
    EXPECT_EQ(wheels_only[i][5], 0.0);
  }
  // Agreeing wheels and IMU: no residual.
  for (ImuReading& r : imu) r.yaw_rad = wrap_angle(3.1 + 0.5 * r.t_s);
  EXPECT_NEAR(slip_features(ticks, imu, robot, 0.1).back()[4], 0.0, 1e-9);
  imu[3].t_s = 0.0;
  EXPECT_THROW(slip_features(ticks, imu, robot, 0.1), std::invalid_argument);
}

// Synthetic drives: on slip one random wheel spins faster (loose ground).
Dataset synthetic_drive(std::mt19937_64& rng, std::size_t n) {
  Dataset d{.feature_count = kSlipFeatureCount};
  std::normal_distribution<double> noise(0.0, 0.02);
  std::uniform_int_distribution<int> wheel(0, 3);
  std::bernoulli_distribution slip(0.2);
  std::uniform_real_distribution<double> spin(0.1, 0.5), turn(-0.2, 0.2);
  for (std::size_t i = 0; i < n; ++i) {
    const bool s = slip(rng);
    const double w = turn(rng);
    std::array<double, 4> v{0.4 - w, 0.4 + w, 0.4 - w, 0.4 + w};
    for (double& x : v) x += noise(rng);
    if (s) v[static_cast<std::size_t>(wheel(rng))] += spin(rng);
    const SlipFeatures f = slip_features_from_velocities(v);
    d.add(f, s);
  }
  return d;
}

TEST(SlipDetector, TreeBeatsOrMatchesTheThresholdOnHeldOutDrives) {
  std::mt19937_64 rng(7);
  std::vector<Dataset> train;
  for (int r = 0; r < 6; ++r) train.push_back(synthetic_drive(rng, 800));
  const Dataset test = synthetic_drive(rng, 3000);
  const SlipModel tree = train_slip_tree(train, SlipTrainingConfig{});
  const SlipModel threshold = train_slip_threshold(train, 0.2);
  const ClassificationStats t = evaluate_slip(tree, test);
  const ClassificationStats b = evaluate_slip(threshold, test);
  EXPECT_GT(t.recall(), 0.85);
  EXPECT_GT(t.precision(), 0.85);
  EXPECT_GT(b.recall(), 0.5);
  EXPECT_GE(t.f1(), b.f1() - 0.02);
  EXPECT_LT(tree.tree.leaf_count(), DecisionTree::train([&] {
              Dataset all{.feature_count = kSlipFeatureCount};
              for (const Dataset& d : train) all.append(d);
              return all;
            }(), SlipTrainingConfig{}.tree).leaf_count() + 1);
}

TEST(SlipModel, TextRoundTripKeepsEveryDecision) {
  std::mt19937_64 rng(8);
  std::vector<Dataset> train{synthetic_drive(rng, 1000), synthetic_drive(rng, 400)};
  for (const SlipModel& model : {train_slip_tree(train, SlipTrainingConfig{}), train_slip_threshold(train, 0.3)}) {
    const std::string text = slip_model_to_text(model);
    const SlipModel back = slip_model_from_text(text, "model.txt");
    EXPECT_EQ(slip_model_to_text(back), text);
    EXPECT_EQ(back.window_s, model.window_s);
    const Dataset probe = synthetic_drive(rng, 500);
    for (std::size_t i = 0; i < probe.size(); ++i) {
      const std::span<const double> r = probe.row(i);
      const SlipFeatures f{r[0], r[1], r[2], r[3]};
      EXPECT_EQ(back.is_slip(f), model.is_slip(f));
    }
  }
}

// Drives where only the IMU's residual tells slip: the wheels agree with each other and the
// spin hides in the sides' difference, which the body's turn (the IMU) does not follow.
Dataset imu_drive(std::mt19937_64& rng, std::size_t n) {
  Dataset d{.feature_count = kSlipFeatureCount};
  std::normal_distribution<double> noise(0.0, 0.01);
  std::bernoulli_distribution slip(0.3);
  std::uniform_real_distribution<double> turn(-0.5, 0.5), spin(0.15, 0.4);
  for (std::size_t i = 0; i < n; ++i) {
    const bool s = slip(rng);
    const double w = turn(rng);  // the body's turn rate [rad/s]
    const double extra = s ? spin(rng) : 0.0;
    const double left = 0.4 - 0.2 * w + noise(rng);
    const double right = 0.4 + 0.2 * w + extra + noise(rng);
    SlipFeatures f = slip_features_from_velocities({left, right, left, right});
    set_imu_slip_features(f, left, right, w + noise(rng), 0.4);
    d.add(f, s);
  }
  return d;
}

TEST(SlipModel, ATreeOnTheImuResidualIsVersion2AndNeedsTheImu) {
  std::mt19937_64 rng(9);
  const std::vector<Dataset> train{imu_drive(rng, 1500), imu_drive(rng, 500)};
  const SlipModel model = train_slip_tree(train, SlipTrainingConfig{});
  ASSERT_TRUE(model.uses_imu());
  const ClassificationStats stats = evaluate_slip(model, imu_drive(rng, 2000));
  EXPECT_GT(stats.recall(), 0.9);
  EXPECT_GT(stats.precision(), 0.9);
  const std::string text = slip_model_to_text(model);
  EXPECT_EQ(text.rfind("rfidslam-slip-model 2\n", 0), 0u) << text;
  const SlipModel back = slip_model_from_text(text, "m2.txt");
  EXPECT_EQ(slip_model_to_text(back), text);
  EXPECT_TRUE(back.uses_imu());
  // The same nodes under a version 1 header: an IMU feature is out of range there.
  std::string v1 = text;
  v1.replace(0, std::string("rfidslam-slip-model 2").size(), "rfidslam-slip-model 1");
  const std::size_t names = v1.find("features ");
  v1.replace(names, v1.find('\n', names) - names, "features dv_left dv_right dv_front dv_rear");
  try {
    slip_model_from_text(v1, "m1.txt");
    FAIL() << "a version 1 model split on an IMU feature";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("node.feature: out of range (version 1 has 4 features)"),
              std::string::npos) << e.what();
  }
  // A wheel-only model (no split on feature 4 or 5) stays version 1.
  std::mt19937_64 rng2(10);
  const SlipModel wheels = train_slip_tree({synthetic_drive(rng2, 1000), synthetic_drive(rng2, 400)},
                                           SlipTrainingConfig{});
  EXPECT_FALSE(wheels.uses_imu());
  EXPECT_EQ(slip_model_to_text(wheels).rfind("rfidslam-slip-model 1\n", 0), 0u);
  // Tracking with a model that needs the IMU, on a run without one: a clear error.
  rfidslam::Run run;
  run.info.robot_description = testing::test_robot();
  std::array<double, 4> travel{};
  for (int i = 0; i <= 10; ++i) {
    testing::add_ticks(run.wheel_ticks, travel, 0.02 * i, 0.4, 0.0, i == 0 ? 0.0 : 0.02, 0.4, 2000.0);
  }
  try {
    track(run, TrackerConfig{.use_scan_matching = false}, &model);
    FAIL() << "tracked without the IMU the model needs";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("uses the IMU's features"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(track(run, TrackerConfig{.use_scan_matching = false}, &wheels));
}

TEST(SlipModel, BadTextNamesLineAndField) {
  const auto error_of = [](const std::string& text) {
    try {
      slip_model_from_text(text, "m.txt");
    } catch (const IoError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("rfidslam-slip-model 3\n").find("m.txt:1: header.version"), std::string::npos);
  EXPECT_NE(error_of("rfidslam-slip-model 1\nkind tree\nwindow_s x\n").find("m.txt:3: window_s: not a number"),
            std::string::npos);
  EXPECT_NE(error_of("rfidslam-slip-model 1\nkind tree\nwindow_s 0.2\nfeatures dv_left dv_right dv_front dv_rear\n"
                     "nodes 3\nnode 0 split 0 0.5 1 2 1 1\nnode 1 leaf 1 0\n")
                .find("m.txt:7: node: missing"),
            std::string::npos);
  EXPECT_NE(error_of("rfidslam-slip-model 1\nkind tree\nwindow_s 0.2\nfeatures dv_left dv_right dv_front dv_rear\n"
                     "nodes 3\nnode 0 split 0 0.5 1 1 1 1\nnode 1 leaf 1 0\nnode 2 leaf 0 1\n")
                .find("two parents"),
            std::string::npos);
  EXPECT_NE(error_of("rfidslam-slip-model 1\nkind threshold\nwindow_s 0.2\nthreshold_m_s 0.1\nextra\n")
                .find("m.txt:5: end"),
            std::string::npos);
}

TEST(SlipDataset, LabelsComeFromTheNearestTruthState) {
  rfidslam::Run run;
  run.info.robot_description = testing::test_robot();
  std::array<double, 4> travel{};
  for (int i = 0; i <= 50; ++i) {
    const double t = 0.02 * i;
    const bool slipping = i > 25;
    testing::add_ticks(run.wheel_ticks, travel, t, 0.4, 0.0, i == 0 ? 0.0 : 0.02, 0.4, 2000.0,
                       slipping ? std::array<double, 4>{0.004, 0, 0, 0} : std::array<double, 4>{});
    run.truth.push_back({t, Pose2(), slipping, false});
  }
  const Dataset d = slip_dataset(run, 0.04);
  ASSERT_EQ(d.size(), 50u);
  EXPECT_EQ(d.labels[0], 0);
  EXPECT_EQ(d.labels[49], 1);
  EXPECT_GT(d.row(49)[0], 0.1);
  run.truth.clear();
  EXPECT_THROW(slip_dataset(run, 0.04), std::invalid_argument);
}

}  // namespace
}  // namespace rfidslam::tracking
