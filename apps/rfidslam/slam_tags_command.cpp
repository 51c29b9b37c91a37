// `rfidslam slam tags RUN... --out OUT [--nonlinear] [--no-scan-matching] [--laser-loops]
// [--slip-model M]`:
// Kleiner's RFID tag SLAM on one or several runs (merged through shared tags).
#include <iostream>
#include <optional>

#include "command.hpp"
#include "rfidslam/experiments/tag_slam_outputs.hpp"
#include "rfidslam/experiments/tracking_outputs.hpp"
#include "rfidslam/io/run_io.hpp"

namespace rfidslam::app {
namespace {

struct Args {
  std::vector<std::string> runs;
  std::string out;
  bool nonlinear = false;
  bool no_scan_matching = false;
  bool laser_loops = false;
  std::string slip_model;  ///< from `rfidslam train-slip`; none = no slip detection
};

void run(const Args& args) {
  std::vector<Run> runs;
  for (const std::string& dir : args.runs) runs.push_back(io::read_run(dir));
  experiments::TagSlamPipelineConfig config;
  config.slam.variant = args.nonlinear ? tags::Variant::kNonlinear : tags::Variant::kLinear;
  config.tracker.use_scan_matching = !args.no_scan_matching;
  config.slam.laser_loops.enabled = args.laser_loops;
  const std::optional<tracking::SlipModel> model = experiments::read_slip_model(args.slip_model);
  const auto result = experiments::run_tag_slam_pipeline(runs, config, model ? &*model : nullptr);
  experiments::write_tag_slam_outputs(args.out, result, config);
  std::cout << experiments::tag_slam_metrics(result, config).dump(2) << "\n";
}

void add_slam_tags_command(CLI::App& parent) {
  auto args = std::make_shared<Args>();
  CLI::App* cmd = parent.add_subcommand("tags", "RFID tag SLAM (Kleiner 2006) on run folders");
  cmd->add_option("runs", args->runs, "run folders (several: merged through shared tags)")
      ->required();
  cmd->add_option("--out", args->out, "output folder")->required();
  cmd->add_flag("--nonlinear", args->nonlinear, "estimate orientation too (non-linear variant)");
  cmd->add_flag("--no-scan-matching", args->no_scan_matching,
                "track with odometry and IMU only (the paper's Fig. 3 setting)");
  cmd->add_flag("--laser-loops", args->laser_loops,
                "also close loops where the laser revisits a place (scan matching against the "
                "earlier visit; beyond the paper, docs/tags.md session 11)");
  cmd->add_option("--slip-model", args->slip_model,
                  "slip detector from 'rfidslam train-slip' (default: no slip detection)");
  cmd->callback([args] { run(*args); });
}

RFIDSLAM_REGISTER_COMMAND("slam", add_slam_tags_command);

}  // namespace
}  // namespace rfidslam::app
