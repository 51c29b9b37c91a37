#include "rfidslam/tracking/slip_detector.hpp"

#include <gtest/gtest.h>

#include <random>

#include "rfidslam/core/errors.hpp"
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
              Dataset all{.feature_count = 4};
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

TEST(SlipModel, BadTextNamesLineAndField) {
  const auto error_of = [](const std::string& text) {
    try {
      slip_model_from_text(text, "m.txt");
    } catch (const IoError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("rfidslam-slip-model 2\n").find("m.txt:1: header.version"), std::string::npos);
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
