// Atomic output: files and folders appear complete or not at all; metrics.json layout.
#include "rfidslam/io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "io_test_util.hpp"
#include "rfidslam/io/metrics.hpp"

namespace rfidslam::io {
namespace {

TEST(AtomicFile, WritesAndReplacesWholeFiles) {
  const TempDir dir;
  write_file_atomic(dir.path() / "a.txt", "first");
  write_file_atomic(dir.path() / "a.txt", "second");
  EXPECT_EQ(read_text(dir.path() / "a.txt"), "second");
  EXPECT_EQ(file_names(dir.path()), std::vector<std::string>{"a.txt"});
}

TEST(AtomicFile, FailureLeavesNothing) {
  const TempDir dir;
  expect_io_error([&] { write_file_atomic(dir.path() / "no" / "a.txt", "x"); },
                  (dir.path() / "no" / "a.txt").string() + ": output folder");
  std::filesystem::create_directory(dir.path() / "sub");
  // Renaming a file over a non-empty folder fails: the temporary file must go.
  write_text(dir.path() / "sub" / "keep", "k");
  EXPECT_THROW(write_file_atomic(dir.path() / "sub", "x"), IoError);
  EXPECT_EQ(file_names(dir.path()), std::vector<std::string>{"sub"});
}

TEST(AtomicDirectory, AppearsOnlyOnCommit) {
  const TempDir dir;
  {
    AtomicDirectory out(dir.path() / "result");
    write_file_atomic(out.path() / "x.txt", "x");
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "result"));
  }  // destroyed without commit, as when an exception passes
  EXPECT_TRUE(file_names(dir.path()).empty());
  AtomicDirectory out(dir.path() / "result");
  write_file_atomic(out.path() / "x.txt", "x");
  out.commit();
  EXPECT_EQ(file_names(dir.path() / "result"), std::vector<std::string>{"x.txt"});
  AtomicDirectory again(dir.path() / "result");
  write_file_atomic(again.path() / "y.txt", "y");
  again.commit();
  EXPECT_EQ(file_names(dir.path() / "result"), std::vector<std::string>{"y.txt"});
  EXPECT_EQ(file_names(dir.path()), std::vector<std::string>{"result"});
}

TEST(WriteJson, IsAtomicAndEndsWithNewline) {
  const TempDir dir;
  write_json(dir.path() / "m.json", nlohmann::json{{"a", 1}});
  EXPECT_EQ(read_text(dir.path() / "m.json"), "{\n  \"a\": 1\n}\n");
}

TEST(Metrics, HasTheDocumentedLayout) {
  Metrics m("rfidslam test");
  m.input("seed", 7).count("poses", 12).timing("total", 0.5);
  m.error("position_m", eval::ErrorStats{0.1, 0.01, 0.09, 0.3, 0.11, 12});
  m.error("heading_deg", eval::ErrorStats{NAN, NAN, NAN, NAN, NAN, 0});
  m.results()["closures"] = 3;
  const nlohmann::ordered_json& j = m.json();
  std::vector<std::string> keys;
  for (const auto& [key, value] : j.items()) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"command", "version", "inputs", "counts", "errors",
                                            "timings_s", "results"}));
  EXPECT_EQ(j["errors"]["position_m"]["rmse"], 0.11);
  EXPECT_EQ(j["errors"]["position_m"]["count"], 12);
  EXPECT_TRUE(j["errors"]["heading_deg"]["mean"].is_null());
  const TempDir dir;
  m.write(dir.path() / "metrics.json");
  EXPECT_EQ(nlohmann::json::parse(read_text(dir.path() / "metrics.json"))["counts"]["poses"], 12);
}

}  // namespace
}  // namespace rfidslam::io
