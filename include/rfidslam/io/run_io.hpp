// Reading and writing run folders: run.yaml plus one JSON Lines file per sensor stream
// (docs/formats.md gives every field of every stream).
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <string_view>

#include "rfidslam/core/run_data.hpp"

namespace rfidslam::io {

/// Reads a run folder. Missing stream files are empty streams; bad content throws IoError
/// naming file, line and field.
Run read_run(const std::filesystem::path& dir);

/// Writes a run folder: into a temporary sibling folder first, renamed when complete.
/// Empty streams get no file. The same Run always gives byte-identical files.
void write_run(const std::filesystem::path& dir, const Run& run);

/// The streams of a run folder, one file each.
enum class RunStream {
  kWheelTicks,
  kImu,
  kScans,
  kOdometry,
  kHfReads,
  kHfDrops,
  kUhfInquiries,
  kTruth,
  kTagTruth,
  kVictims,
};
inline constexpr std::array<RunStream, 10> kRunStreams = {
    RunStream::kWheelTicks, RunStream::kImu,     RunStream::kScans,
    RunStream::kOdometry,   RunStream::kHfReads, RunStream::kHfDrops,
    RunStream::kUhfInquiries, RunStream::kTruth, RunStream::kTagTruth,
    RunStream::kVictims};

/// File name of a stream in the run folder, e.g. "wheel_ticks.jsonl".
std::string_view run_stream_file(RunStream stream);
/// Number of records of a stream in a run.
std::size_t run_stream_size(const Run& run, RunStream stream);
/// First and last time stamp of a timed stream [s]; false for an empty or untimed stream.
bool run_stream_span(const Run& run, RunStream stream, double& first_s, double& last_s);

/// Parses a stream file's text into `run` (replacing that stream); `source` names it in errors.
void parse_run_stream(std::string_view text, RunStream stream, const std::string& source,
                      Run& run);
/// The stream as JSON Lines text (what write_run writes). Throws IoError for non-finite
/// values or times that go backwards.
std::string format_run_stream(const Run& run, RunStream stream);

/// run.yaml: parse and format.
RunInfo parse_run_info(const std::string& yaml_text, const std::string& source = "run.yaml");
std::string format_run_info(const RunInfo& info);

}  // namespace rfidslam::io
