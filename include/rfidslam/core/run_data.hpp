// The sensor streams and ground truth of one robot's run: the in-memory form of a run folder
// (docs/formats.md). Simulators produce it, io reads and writes it, estimators consume it.
// Times are seconds since the start of the run; all streams are sorted by time.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rfidslam/core/ids.hpp"
#include "rfidslam/core/pose2.hpp"
#include "rfidslam/core/types.hpp"

namespace rfidslam {

/// Wheel order in every 4-wheel record.
enum class Wheel : int { kFrontLeft = 0, kFrontRight = 1, kRearLeft = 2, kRearRight = 3 };

/// Cumulative encoder counts of the four wheels at one instant.
struct WheelTicks {
  double t_s = 0.0;
  std::array<std::int64_t, 4> ticks{};  ///< indexed by Wheel
};

/// One IMU reading: yaw (absolute, drifting slowly) and yaw rate.
struct ImuReading {
  double t_s = 0.0;
  double yaw_rad = 0.0;
  double yaw_rate_rad_s = 0.0;
};

/// One laser scan, beams counter-clockwise from angle_min_rad in the laser's frame.
/// A beam without return reads range_max_m (or more, in real logs).
struct LaserScan {
  double t_s = 0.0;
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  double range_max_m = 0.0;
  std::vector<float> ranges_m;
};

/// A pose with a time stamp: integrated odometry of real logs, or ground truth.
struct StampedPose {
  double t_s = 0.0;
  Pose2 pose;
};

/// Ground truth of the robot at one instant, with what the slip detector is trained on.
struct TruthState {
  double t_s = 0.0;
  Pose2 pose;
  bool slipping = false;  ///< wheels turn but the body does not move as they say
  bool stuck = false;     ///< pushing against an obstacle
};

/// The HF reader detected a floor tag under its antenna.
struct HfTagRead {
  double t_s = 0.0;
  TagId tag;
};

/// The tag dropper released a tag at the robot's current place.
struct HfTagDrop {
  double t_s = 0.0;
  TagId tag;
};

/// How often one tag was detected by one antenna during one UHF inquiry.
struct UhfTagCount {
  TagId tag;
  std::uint32_t count = 0;
};

/// Detections of one antenna in one inquiry.
struct UhfAntennaReads {
  std::uint32_t antenna = 0;  ///< index into RobotDescription::T_robot_uhf_antennas
  std::vector<UhfTagCount> tags;
};

/// One UHF inquiry: per antenna, which tags were detected how often.
struct UhfInquiry {
  double t_s = 0.0;
  double power_dbm = 30.0;  ///< transmit power per antenna
  std::vector<UhfAntennaReads> antennas;
};

/// What is true about a tag in the world (for evaluation only).
struct TagTruth {
  enum class Kind { kHf, kUhf };
  TagId tag;
  Kind kind = Kind::kHf;
  Vec2 position = Vec2::Zero();
  double facing_rad = 0.0;  ///< UHF tags: direction the tag's face points to
};

/// A victim in the world (for evaluation only).
struct VictimTruth {
  std::uint32_t id = 0;
  Vec2 position = Vec2::Zero();
};

/// The robot's geometry and sensor mounting, needed to interpret its streams.
struct RobotDescription {
  std::string name = "robot";
  double ticks_per_metre = 0.0;  ///< encoder ticks per metre of wheel travel
  double track_width_m = 0.0;    ///< distance between left and right wheels
  double wheelbase_m = 0.0;      ///< distance between front and rear axles
  Pose2 T_robot_laser;
  Pose2 T_robot_hf_antenna;
  Vec2 hf_antenna_size_m = Vec2::Zero();  ///< along and across the heading
  std::vector<Pose2> T_robot_uhf_antennas;
};

/// What produced a run (run.yaml).
struct RunInfo {
  std::string producer;          ///< e.g. "rfidslam simulate"
  std::string version;           ///< rfidslam version that wrote it
  std::uint64_t seed = 0;
  std::string world;             ///< world file or generator description
  RobotId robot;
  RobotDescription robot_description;
  std::map<std::string, std::string> parameters;  ///< further settings, as text
};

/// All streams of one robot's run. Streams that a source does not have stay empty.
struct Run {
  RunInfo info;
  std::vector<WheelTicks> wheel_ticks;
  std::vector<ImuReading> imu;
  std::vector<LaserScan> scans;
  std::vector<StampedPose> odometry;  ///< integrated odometry, where a log provides it
  std::vector<HfTagRead> hf_reads;
  std::vector<HfTagDrop> hf_drops;
  std::vector<UhfInquiry> uhf_inquiries;
  std::vector<TruthState> truth;  ///< ground truth trajectory, where known
  std::vector<TagTruth> tag_truth;
  std::vector<VictimTruth> victim_truth;
};

}  // namespace rfidslam
