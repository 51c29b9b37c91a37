// Robot presets and configuration errors.
#include "rfidslam/sim/robot_config.hpp"

#include <gtest/gtest.h>

#include <string>

#include "rfidslam/core/errors.hpp"

namespace rfidslam::sim {
namespace {

std::string error_of(const RobotConfig& config) {
  try {
    config.validate();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotConfig, EveryPresetIsValid) {
  for (const std::string& name : robot_preset_names()) {
    EXPECT_NO_THROW(robot_preset(name).validate()) << name;
    EXPECT_EQ(robot_preset(name).name, name);
  }
  EXPECT_NO_THROW(RobotConfig{}.validate());
}

TEST(RobotConfig, DefaultHasEverySensorAndDropsTags) {
  const RobotConfig r = robot_preset("default");
  EXPECT_TRUE(r.imu.enabled && r.laser.enabled && r.hf.enabled && r.dropper.enabled &&
              r.uhf.enabled);
  EXPECT_EQ(r.uhf.T_robot_antennas.size(), 4U);
  EXPECT_EQ(r.laser.beams, 682);
}

TEST(RobotConfig, UnknownPresetNamesTheKnownOnes) {
  try {
    robot_preset("zerg");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("vorst"), std::string::npos) << e.what();
  }
}

TEST(RobotConfig, BadFieldsAreNamed) {
  RobotConfig r;
  r.laser.beams = 1;
  EXPECT_NE(error_of(r).find("laser.beams"), std::string::npos) << error_of(r);
  r = RobotConfig{};
  r.drive.max_speed_m_s = -1.0;
  EXPECT_NE(error_of(r).find("drive.max_speed_m_s"), std::string::npos);
  r = RobotConfig{};
  r.uhf.model.path_loss_exponent = 0.5;
  EXPECT_NE(error_of(r).find("uhf.model.path_loss_exponent"), std::string::npos);
  r = RobotConfig{};
  r.encoders.noise.wheel_sigma_m = -0.1;
  EXPECT_NE(error_of(r).find("encoders.noise.wheel_sigma_m"), std::string::npos);
  r = RobotConfig{};
  r.slip.min_loss = 0.9;
  r.slip.max_loss = 0.5;
  EXPECT_NE(error_of(r).find("slip.min_loss"), std::string::npos);
  r = RobotConfig{};
  r.slip.correlation_s = 0.0;
  EXPECT_NE(error_of(r).find("slip.correlation_s"), std::string::npos);
  r = RobotConfig{};
  r.slip.wheel_spread = -0.1;
  EXPECT_NE(error_of(r).find("slip.wheel_spread"), std::string::npos);
  r = RobotConfig{};
  r.slip.stuck_grip_max = 1.5;
  EXPECT_NE(error_of(r).find("slip.stuck_grip_max"), std::string::npos);
  r = RobotConfig{};
  r.hf.enabled = false;
  EXPECT_NE(error_of(r).find("dropper.enabled"), std::string::npos);
  r = RobotConfig{};
  r.uhf.T_robot_antennas.clear();
  EXPECT_NE(error_of(r).find("uhf.antennas"), std::string::npos);
}

TEST(RobotConfig, DescriptionCarriesGeometry) {
  const RobotConfig r = robot_preset("default");
  const RobotDescription d = r.description();
  EXPECT_EQ(d.ticks_per_metre, r.encoders.ticks_per_metre);
  EXPECT_EQ(d.track_width_m, r.drive.track_width_m);
  EXPECT_EQ(d.T_robot_uhf_antennas.size(), 4U);
  EXPECT_TRUE(robot_preset("kleiner").description().T_robot_uhf_antennas.empty());
}

TEST(OdometryNoise, NamesRoundTrip) {
  for (const OdometryNoiseLevel level : kOdometryNoiseLevels) {
    EXPECT_EQ(parse_odometry_noise_level(to_string(level)), level);
  }
  EXPECT_FALSE(parse_odometry_noise_level("terrible"));
}

}  // namespace
}  // namespace rfidslam::sim
