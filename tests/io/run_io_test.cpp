// Run folders: every stream round-trips exactly, files are deterministic, bad input is
// reported with file:line: field, and a failed write leaves nothing behind.
#include "rfidslam/io/run_io.hpp"

#include <gtest/gtest.h>

#include <random>

#include "io_test_util.hpp"
#include "rfidslam/core/errors.hpp"
#include "test_support.hpp"

namespace rfidslam::io {
namespace {

using RunData = rfidslam::Run;  // gtest's Test::Run hides the name inside TEST bodies

/// A run with every stream filled with random values, times increasing.
RunData random_run(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::uniform_real_distribution<float> range(0.0f, 4.0f);
  std::uniform_int_distribution<std::int64_t> ticks(-100000, 100000);
  RunData run;
  run.info.producer = "rfidslam simulate \"quoted\"";
  run.info.version = "0.1.0";
  run.info.seed = 18446744073709551615ull;
  run.info.world = "worlds/a b.yaml";
  run.info.robot = RobotId{3};
  RobotDescription& d = run.info.robot_description;
  d.name = "lurker";
  d.ticks_per_metre = 1234.5678901234567;
  d.track_width_m = 0.1 + 1e-17;
  d.wheelbase_m = 1e-7;
  d.T_robot_laser = testing::random_pose(rng, 0.3);
  d.T_robot_hf_antenna = testing::random_pose(rng, 0.3);
  d.hf_antenna_size_m = Vec2(0.3, 0.2);
  d.T_robot_uhf_antennas = {testing::random_pose(rng, 0.3), testing::random_pose(rng, 0.3)};
  run.info.parameters = {{"noise", "3"}, {"map: x", "a\nb"}};
  double t = 0.0;
  for (int i = 0; i < 5; ++i) {
    t += 0.1 * (i % 2);  // equal times are allowed
    run.wheel_ticks.push_back({t, {ticks(rng), ticks(rng), ticks(rng), ticks(rng)}});
    run.imu.push_back({t, u(rng), u(rng)});
    LaserScan scan{t, -2.0943951023931953, 0.006135923151542565, 4.0, {}};
    for (int b = 0; b < 7; ++b) scan.ranges_m.push_back(range(rng));
    run.scans.push_back(scan);
    run.odometry.push_back({t, testing::random_pose(rng)});
    run.truth.push_back({t, testing::random_pose(rng), i == 2, i == 3});
    run.hf_reads.push_back({t, TagId{static_cast<std::uint64_t>(i) << 40}});
    run.hf_drops.push_back({t, TagId{static_cast<std::uint64_t>(i)}});
    UhfInquiry inquiry{t, 27.5, {}};
    inquiry.antennas.push_back({0, {{TagId{1}, 3}, {TagId{9}, 1}}});
    inquiry.antennas.push_back({1, {}});
    run.uhf_inquiries.push_back(inquiry);
    run.tag_truth.push_back({TagId{static_cast<std::uint64_t>(100 + i)},
                             i % 2 ? TagTruth::Kind::kUhf : TagTruth::Kind::kHf,
                             Vec2(u(rng), u(rng)), u(rng)});
    run.victim_truth.push_back({static_cast<std::uint32_t>(i), Vec2(u(rng), u(rng))});
  }
  return run;
}

void expect_same_run(const RunData& a, const RunData& b) {
  EXPECT_EQ(a.info.producer, b.info.producer);
  EXPECT_EQ(a.info.version, b.info.version);
  EXPECT_EQ(a.info.seed, b.info.seed);
  EXPECT_EQ(a.info.world, b.info.world);
  EXPECT_EQ(a.info.robot, b.info.robot);
  EXPECT_EQ(a.info.parameters, b.info.parameters);
  const RobotDescription& da = a.info.robot_description;
  const RobotDescription& db = b.info.robot_description;
  EXPECT_EQ(da.name, db.name);
  EXPECT_EQ(da.ticks_per_metre, db.ticks_per_metre);
  EXPECT_EQ(da.track_width_m, db.track_width_m);
  EXPECT_EQ(da.wheelbase_m, db.wheelbase_m);
  EXPECT_POSE_NEAR(da.T_robot_laser, db.T_robot_laser, 1e-15);
  EXPECT_POSE_NEAR(da.T_robot_hf_antenna, db.T_robot_hf_antenna, 1e-15);
  EXPECT_EQ(da.hf_antenna_size_m, db.hf_antenna_size_m);
  ASSERT_EQ(da.T_robot_uhf_antennas.size(), db.T_robot_uhf_antennas.size());
  // Text must also agree exactly: formatting both gives the same bytes.
  for (const RunStream s : kRunStreams) {
    EXPECT_EQ(run_stream_size(a, s), run_stream_size(b, s)) << run_stream_file(s);
    EXPECT_EQ(format_run_stream(a, s), format_run_stream(b, s)) << run_stream_file(s);
  }
  ASSERT_EQ(a.scans.size(), b.scans.size());
  for (std::size_t i = 0; i < a.scans.size(); ++i) EXPECT_EQ(a.scans[i].ranges_m, b.scans[i].ranges_m);
  for (std::size_t i = 0; i < a.wheel_ticks.size(); ++i) {
    EXPECT_EQ(a.wheel_ticks[i].ticks, b.wheel_ticks[i].ticks);
    EXPECT_EQ(a.imu[i].yaw_rad, b.imu[i].yaw_rad);
    EXPECT_EQ(a.truth[i].slipping, b.truth[i].slipping);
    EXPECT_EQ(a.hf_reads[i].tag, b.hf_reads[i].tag);
    EXPECT_EQ(a.uhf_inquiries[i].antennas[0].tags[1].count,
              b.uhf_inquiries[i].antennas[0].tags[1].count);
    EXPECT_EQ(a.tag_truth[i].kind, b.tag_truth[i].kind);
    EXPECT_EQ(a.victim_truth[i].position, b.victim_truth[i].position);
  }
}

TEST(RunIo, FolderRoundTripIsExact) {
  std::mt19937_64 rng(21);
  const TempDir dir;
  for (int trial = 0; trial < 5; ++trial) {
    const RunData run = random_run(rng);
    write_run(dir.path() / "run", run);
    expect_same_run(run, read_run(dir.path() / "run"));
  }
  EXPECT_EQ(file_names(dir.path()), std::vector<std::string>{"run"});
}

TEST(RunIo, SameRunGivesByteIdenticalFiles) {
  std::mt19937_64 rng(22);
  const RunData run = random_run(rng);
  const TempDir dir;
  write_run(dir.path() / "a", run);
  write_run(dir.path() / "b", read_run(dir.path() / "a"));
  const std::vector<std::string> names = file_names(dir.path() / "a");
  EXPECT_EQ(names.size(), 11u);
  EXPECT_EQ(names, file_names(dir.path() / "b"));
  for (const std::string& name : names) {
    EXPECT_EQ(read_text(dir.path() / "a" / name), read_text(dir.path() / "b" / name)) << name;
  }
}

TEST(RunIo, EmptyStreamsHaveNoFileAndReadBackEmpty) {
  const TempDir dir;
  RunData run;
  run.imu.push_back({1.5, 0.25, -0.5});
  write_run(dir.path() / "run", run);
  EXPECT_EQ(file_names(dir.path() / "run"), (std::vector<std::string>{"imu.jsonl", "run.yaml"}));
  EXPECT_EQ(read_text(dir.path() / "run" / "imu.jsonl"),
            "{\"t_s\":1.5,\"yaw_rad\":0.25,\"yaw_rate_rad_s\":-0.5}\n");
  const RunData back = read_run(dir.path() / "run");
  EXPECT_EQ(back.imu.size(), 1u);
  EXPECT_TRUE(back.scans.empty());
}

TEST(RunIo, RewritingReplacesTheOldFolder) {
  const TempDir dir;
  std::mt19937_64 rng(23);
  write_run(dir.path() / "run", random_run(rng));
  write_run(dir.path() / "run", RunData{});
  EXPECT_EQ(file_names(dir.path() / "run"), std::vector<std::string>{"run.yaml"});
  EXPECT_EQ(file_names(dir.path()), std::vector<std::string>{"run"});
}

TEST(RunIo, FailedWriteLeavesNothing) {
  const TempDir dir;
  RunData run;
  run.imu = {{2.0, 0, 0}, {1.0, 0, 0}};
  expect_io_error([&] { write_run(dir.path() / "run", run); },
                  "imu.jsonl:2: t_s: time goes backwards: 1 after 2");
  run.imu = {{0.0, std::nan(""), 0}};
  expect_io_error([&] { write_run(dir.path() / "run", run); },
                  "imu.jsonl:1: yaw_rad: cannot write a non-finite number");
  run.imu.clear();
  run.uhf_inquiries = {{0.0, 30.0, {{2, {}}}}};
  expect_io_error([&] { write_run(dir.path() / "run", run); }, "uhf_inquiries.jsonl: antenna:");
  EXPECT_TRUE(file_names(dir.path()).empty());
}

struct BadLine {
  RunStream stream;
  const char* text;
  const char* message;
};

TEST(RunIo, RejectsBadStreamsWithFileLineAndField) {
  const BadLine cases[] = {
      {RunStream::kImu, "{\"t_s\":1,\"yaw_rad\":0,\"yaw_rate_rad_s\":0}\n{\"t_s\":0.5,\"yaw_rad\":0,"
                        "\"yaw_rate_rad_s\":0}\n",
       "s.jsonl:2: t_s: time goes backwards: 0.5 after 1"},
      {RunStream::kImu, "{\"t_s\":1,\"yaw_rad\":0}\n", "s.jsonl:1: yaw_rate_rad_s: missing key"},
      {RunStream::kImu, "{\"t_s\":1,\"yaw_rad\":0,\"yaw_rate_rad_s\":0,\"yaw\":1}\n",
       "s.jsonl:1: yaw: unknown key"},
      {RunStream::kImu, "{\"t_s\":\"1\",\"yaw_rad\":0,\"yaw_rate_rad_s\":0}\n",
       "s.jsonl:1: t_s: expected a number, got string"},
      {RunStream::kImu, "{\"t_s\":NaN,\"yaw_rad\":0,\"yaw_rate_rad_s\":0}\n",
       "s.jsonl:1: invalid JSON"},
      {RunStream::kImu, "{\"t_s\":1e999,\"yaw_rad\":0,\"yaw_rate_rad_s\":0}\n", "s.jsonl:1: "},
      {RunStream::kImu, "\n\n{\"t_s\":1,\"yaw_rad\":0,\"yaw_r", "s.jsonl:3: invalid JSON"},
      {RunStream::kImu, "[1,2]\n", "s.jsonl:1: expected a JSON object, got array"},
      {RunStream::kWheelTicks, "{\"t_s\":0,\"ticks\":[1,2,3]}\n",
       "s.jsonl:1: ticks: expected 4 counts"},
      {RunStream::kWheelTicks, "{\"t_s\":0,\"ticks\":[1,2,3,4.5]}\n",
       "s.jsonl:1: ticks[3]: expected an integer, got number"},
      {RunStream::kScans, "{\"t_s\":0,\"angle_min_rad\":0,\"angle_increment_rad\":0.1,"
                          "\"range_max_m\":4,\"ranges_m\":[1,-2]}\n",
       "s.jsonl:1: ranges_m[1]: range must not be negative"},
      {RunStream::kScans, "{\"t_s\":0,\"angle_min_rad\":0,\"angle_increment_rad\":0.1,"
                          "\"range_max_m\":0,\"ranges_m\":[]}\n",
       "s.jsonl:1: range_max_m: must be positive"},
      {RunStream::kHfReads, "{\"t_s\":0,\"tag\":-1}\n", "s.jsonl:1: tag: must not be negative"},
      {RunStream::kTruth, "{\"t_s\":0,\"x\":0,\"y\":0,\"yaw_rad\":0,\"slipping\":1,\"stuck\":false}\n",
       "s.jsonl:1: slipping: expected true or false, got number"},
      {RunStream::kUhfInquiries,
       "{\"t_s\":0,\"power_dbm\":30,\"antennas\":[{\"antenna\":0,\"tags\":[{\"tag\":1,\"count\":1},"
       "{\"tag\":1,\"count\":2}]}]}\n",
       "s.jsonl:1: antennas[0].tags[1].tag: duplicate tag 1 for this antenna"},
      {RunStream::kUhfInquiries,
       "{\"t_s\":0,\"power_dbm\":30,\"antennas\":[{\"antenna\":0,\"tags\":[]},"
       "{\"antenna\":0,\"tags\":[]}]}\n",
       "s.jsonl:1: antennas[1].antenna: duplicate antenna 0"},
      {RunStream::kUhfInquiries,
       "{\"t_s\":0,\"power_dbm\":30,\"antennas\":[{\"antenna\":0,\"tags\":[{\"tag\":1}]}]}\n",
       "s.jsonl:1: antennas[0].tags[0].count: missing key"},
      {RunStream::kTagTruth,
       "{\"tag\":1,\"kind\":\"hf\",\"x\":0,\"y\":0,\"facing_rad\":0}\n"
       "{\"tag\":1,\"kind\":\"uhf\",\"x\":0,\"y\":0,\"facing_rad\":0}\n",
       "s.jsonl:2: tag: duplicate tag 1"},
      {RunStream::kTagTruth, "{\"tag\":1,\"kind\":\"lf\",\"x\":0,\"y\":0,\"facing_rad\":0}\n",
       "s.jsonl:1: kind: expected \"hf\" or \"uhf\", got \"lf\""},
      {RunStream::kVictims, "{\"id\":1,\"x\":0,\"y\":0}\n{\"id\":1,\"x\":1,\"y\":0}\n",
       "s.jsonl:2: id: duplicate id 1"},
  };
  for (const BadLine& c : cases) {
    SCOPED_TRACE(c.text);
    RunData run;
    expect_io_error([&] { parse_run_stream(c.text, c.stream, "s.jsonl", run); }, c.message);
  }
}

TEST(RunIo, RejectsBadRunYaml) {
  expect_io_error([] { parse_run_info("format: 1\nseed: -3\n", "r.yaml"); },
                  "r.yaml:2: seed: expected a non-negative integer, got '-3'");
  expect_io_error([] { parse_run_info("format: 1\nsede: 3\n", "r.yaml"); },
                  "r.yaml:2: sede: unknown key");
  expect_io_error([] { parse_run_info("seed: 3\n", "r.yaml"); },
                  "r.yaml:1: format: required key is missing");
  expect_io_error([] { parse_run_info("format: 2\n", "r.yaml"); },
                  "r.yaml: format: unsupported run folder format 2");
  expect_io_error([] { parse_run_info("format: 1\nrobot_description:\n  T_robot_laser: [1, 2]\n",
                                      "r.yaml"); },
                  "r.yaml:3: robot_description.T_robot_laser: expected a list of 3 numbers");
  expect_io_error([] { parse_run_info("format: 1\nworld: [a\n", "r.yaml"); },
                  "r.yaml:3: invalid YAML");
}

TEST(RunIo, ReadRunNamesTheFolderProblem) {
  const TempDir dir;
  expect_io_error([&] { read_run(dir.path() / "none"); }, (dir.path() / "none").string());
  std::filesystem::create_directory(dir.path() / "run");
  expect_io_error([&] { read_run(dir.path() / "run"); },
                  (dir.path() / "run" / "run.yaml").string() + ": missing run.yaml");
  write_text(dir.path() / "run" / "run.yaml", "format: 1\n");
  write_text(dir.path() / "run" / "hf_reads.jsonl", "{\"t_s\":0,\"tag\":1}\n{\"t_s\":0}\n");
  expect_io_error([&] { read_run(dir.path() / "run"); },
                  (dir.path() / "run" / "hf_reads.jsonl").string() + ":2: tag: missing key");
}

}  // namespace
}  // namespace rfidslam::io
