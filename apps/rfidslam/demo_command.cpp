// `rfidslam demo --out DIR [--seed S] [--area M2] [--width PX]`: runs the demo steps
// (viz/demo.hpp) and writes DIR/report.html and DIR/metrics.json.
#include <iostream>
#include <memory>

#include "command.hpp"
#include "rfidslam/experiments/demo_steps.hpp"
#include "terminal.hpp"

namespace rfidslam::app {
namespace {

struct DemoArgs {
  std::string out;
  viz::DemoConfig config;
};

void add_demo_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("demo", "Run the demo mission and write an HTML report");
  auto args = std::make_shared<DemoArgs>();
  cmd->add_option("--out", args->out, "output folder (created; replaced if an earlier demo)")
      ->required();
  cmd->add_option("--seed", args->config.seed, "master seed")->capture_default_str();
  cmd->add_option("--area", args->config.free_area_m2, "free area of the building [m^2]")
      ->capture_default_str();
  cmd->add_option("--width", args->config.image_width_px, "width of map pictures [px]")
      ->capture_default_str();
  cmd->callback([args] {
    const viz::DemoSummary summary = viz::run_demo(
        args->config, args->out, experiments::mission_demo_steps(), terminal_progress());
    std::cout << summary.report.string() << '\n';
  });
}

RFIDSLAM_REGISTER_COMMAND("", add_demo_command);

}  // namespace
}  // namespace rfidslam::app
