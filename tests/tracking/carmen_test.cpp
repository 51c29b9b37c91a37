// Readers of real laser logs (io/carmen.hpp): CARMEN lines, the scan JSON, relation files, and
// the shared Intel data when it is present.
#include "rfidslam/io/carmen.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/run_io.hpp"
#include "test_support.hpp"

namespace rfidslam::io {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const IoError& e) {
    return e.what();
  }
  return "no error";
}

TEST(CarmenLog, ReadsFlaserRobotlaserAndOdom) {
  const std::string text =
      "# comment\nPARAM robot_frontlaser_offset 0.0 nohost 0\n"
      "ODOM 0 0 0 0 0 0 99.5 host 99.5\n"
      "FLASER 3 1.0 2.0 81.83 1 2 0.5 1.1 2.1 0.6 100.0 host 100.0\n"
      "NEFF 12.0\n"
      "ROBOTLASER1 0 -1.5 3.0 1.5 50.0 0.01 0 3 1.0 1.5 2.0 0 0 0 0 3 4 0.7 0 0 0 0 0 100.5 host 100.5\n";
  const rfidslam::Run run = parse_carmen_log(text, "log.clf");
  ASSERT_EQ(run.scans.size(), 2u);
  EXPECT_EQ(run.info.parameters.at(std::string(kTimeOriginKey)), "100");
  EXPECT_DOUBLE_EQ(run.scans[0].t_s, 0.0);
  EXPECT_DOUBLE_EQ(run.scans[1].t_s, 0.5);
  EXPECT_DOUBLE_EQ(run.scans[0].angle_min_rad, -kPi / 2);
  EXPECT_DOUBLE_EQ(run.scans[0].angle_increment_rad, kPi / 2);
  EXPECT_NEAR(run.scans[0].range_max_m, 81.83, 1e-5);  // the log's largest reading
  EXPECT_DOUBLE_EQ(run.scans[1].angle_min_rad, -1.5);
  EXPECT_DOUBLE_EQ(run.scans[1].range_max_m, 50.0);
  // FLASER odom fields are odometry; ROBOTLASER1's robot pose too (no odom fields there).
  ASSERT_EQ(run.odometry.size(), 2u);
  EXPECT_DOUBLE_EQ(run.odometry[0].pose.x(), 1.1);
  EXPECT_DOUBLE_EQ(run.odometry[1].pose.y(), 4.0);
  EXPECT_TRUE(run.truth.empty());
  const rfidslam::Run truth = parse_carmen_log(text, "log.clf", {.pose_role = LogPoseRole::kTruth});
  ASSERT_EQ(truth.truth.size(), 2u);
  EXPECT_DOUBLE_EQ(truth.truth[0].pose.x(), 1.0);
}

TEST(CarmenLog, BadLinesNameFileLineAndField) {
  EXPECT_NE(error_of([] { parse_carmen_log("FLASER 3 1.0 2.0 0 0 0 0 0 0 1 h 1\n", "a.log"); })
                .find("a.log:1:"),
            std::string::npos);  // one range short: the pose fields shift and run out
  EXPECT_NE(error_of([] { parse_carmen_log("FLASER 2 1.0 2.0 0 0 0 0 0 0 1 h 1 7\n", "a.log"); })
                .find("a.log:1: num_readings: more values"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_carmen_log("FLASER 2 1.0 nan 0 0 0 0 0 0 1 h 1\n", "a.log"); })
                .find("a.log:1: range[1]"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_carmen_log("FLASER 2 1.0 1.5e77 0 0 0 0 0 0 1 h 1\n", "a.log"); })
                .find("a.log:1: range[1]: range beyond"),
            std::string::npos);  // float would make it inf (found by fuzz_carmen)
  EXPECT_NE(error_of([] {
              parse_carmen_log("FLASER 1 1.0 0 0 0 0 0 0 5 h 5\nFLASER 1 1.0 0 0 0 0 0 0 3.5 h 3.5\n", "a.log");
            }).find("a.log:2: ipc_timestamp: time goes backwards"),
            std::string::npos);
  // Jitter below the tolerance is put back in order.
  const rfidslam::Run jitter = parse_carmen_log(
      "FLASER 1 1.0 0 0 0 0 0 0 5 h 5\nFLASER 1 2.0 0 0 0 0 0 0 4.9 h 4.9\n", "a.log");
  EXPECT_FLOAT_EQ(jitter.scans[0].ranges_m[0], 2.0f);
  EXPECT_EQ(jitter.info.parameters.at("reordered"), "1");
  EXPECT_NE(error_of([] { parse_carmen_log("ODOM 0 0 0 0 0 0 1 h 1\n", "a.log"); }).find("no FLASER"),
            std::string::npos);
}

TEST(ScanJson, ReadsRecordsInStampOrder) {
  const std::string text =
      R"({"map":{"20.5":{"x":1,"y":2,"theta":0.1,"range":[1,2,3]},)"
      R"("10.25":{"x":0,"y":0,"theta":0,"range":[4,5,6]}}})";
  const rfidslam::Run run = parse_scan_json(text, "s.json");
  ASSERT_EQ(run.scans.size(), 2u);
  EXPECT_DOUBLE_EQ(run.scans[1].t_s, 10.25);
  EXPECT_FLOAT_EQ(run.scans[0].ranges_m[0], 4.0f);
  EXPECT_DOUBLE_EQ(run.odometry[1].pose.x(), 1.0);
  EXPECT_NE(error_of([] {
              parse_scan_json(R"({"map":{"1":{"x":0,"y":0,"theta":0,"range":[1,2]},"2":{"x":0,"y":0,"theta":0,"range":[1]}}})", "s.json");
            }).find("s.json: map.2.range: has 1 beams, the first scan 2"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_scan_json(R"({"map":{"1":{"x":0,"theta":0,"range":[1]}}})", "s.json"); })
                .find("map.1.y"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_scan_json("{\"map\":\n{\"1\": nope}", "s.json"); }).find("s.json:2:"),
            std::string::npos);
  // A range beyond any laser (float would make it inf) is an error (found by fuzz_carmen).
  EXPECT_NE(error_of([] { parse_scan_json(R"({"map":{"1":{"x":0,"y":0,"theta":0,"range":[1e77]}}})", "s.json"); })
                .find("map.1.range[0]"),
            std::string::npos);
  // A number beyond double's range (found by fuzz_scan_json) is an IoError, not a crash.
  EXPECT_NE(error_of([] { parse_scan_json(R"({"map": 5e555})", "s.json"); }).find("s.json"),
            std::string::npos);
}

TEST(Relations, ParsesAndRejectsShortLines) {
  const std::vector<LogRelation> r = parse_relations("1.5 2.5 0.1 0.2 0 0 0 0.3\n", "r.txt");
  ASSERT_EQ(r.size(), 1u);
  EXPECT_DOUBLE_EQ(r[0].t2_s, 2.5);
  EXPECT_DOUBLE_EQ(r[0].T_1_2.yaw(), 0.3);
  EXPECT_NE(error_of([] { parse_relations("1 2 3\n", "r.txt"); }).find("r.txt:1: y"), std::string::npos);
}

TEST(ClipLaserRange, MakesLongReadingsFar) {
  rfidslam::Run run;
  run.scans.push_back({.range_max_m = 81.83, .ranges_m = {1.0f, 5.0f, 81.83f}});
  clip_laser_range(run, 4.0);
  EXPECT_EQ(run.scans[0].ranges_m, (std::vector<float>{1.0f, 4.0f, 4.0f}));
  EXPECT_DOUBLE_EQ(run.scans[0].range_max_m, 4.0);
}

TEST(ReadAnyRun, TellsFoldersScanJsonAndCarmenLogsApart) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("rfidslam_any_run_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  };
  // A scan JSON without the extension is known by its leading '{'.
  const auto json = write("scans", R"( {"map":{"1":{"x":0,"y":0,"theta":0,"range":[4,5]}}})");
  EXPECT_EQ(read_any_run(json).scans.size(), 1u);
  const auto log = write("a.log", "FLASER 2 1.0 2.0 1 2 0.5 1.1 2.1 0.6 100.0 host 100.0\n");
  EXPECT_EQ(read_any_run(log).scans.size(), 1u);
  rfidslam::Run run;
  run.truth.push_back({.t_s = 0.0, .pose = {}});
  write_run(dir / "run", run);
  EXPECT_EQ(read_any_run(dir / "run").truth.size(), 1u);
  // Neither: the CARMEN reader says why.
  EXPECT_NE(error_of([&] { read_any_run(write("empty.txt", "")); }), "no error");
  std::filesystem::remove_all(dir);
}

TEST(SharedLogs, IntelJsonAndCorrectedLogAgree) {
  RFIDSLAM_REQUIRE_DATASET(json, "laser/xiaofeng419_SLAM-2D-LIDAR-SCAN/PreprocessedData/intel_gfs");
  RFIDSLAM_REQUIRE_DATASET(log, "laser/acschaefer_ple/intel-corrected.log.gz");
  RFIDSLAM_REQUIRE_DATASET(relations, "laser/xiaofeng419_SLAM-2D-LIDAR-SCAN/RawData/intel.relations");
  const rfidslam::Run raw = read_scan_json(json);
  EXPECT_EQ(raw.scans.size(), 910u);
  EXPECT_EQ(raw.scans[0].ranges_m.size(), 180u);
  EXPECT_NEAR(raw.scans[0].range_max_m, 81.83, 1e-3);
  const rfidslam::Run corrected = read_carmen_log(log, {.pose_role = LogPoseRole::kTruth});
  EXPECT_EQ(corrected.scans.size(), 910u);
  EXPECT_EQ(corrected.truth.size(), 910u);
  EXPECT_EQ(read_relations(relations).size(), 2984u);
}

}  // namespace
}  // namespace rfidslam::io
