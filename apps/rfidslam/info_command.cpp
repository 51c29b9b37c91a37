// `rfidslam info FILE`: prints one JSON object saying what a graph, map, run folder or TUM
// trajectory holds (io::describe_file; fields in docs/formats.md).
#include <iostream>
#include <memory>

#include "command.hpp"
#include "rfidslam/io/file_info.hpp"

namespace rfidslam::app {
namespace {

void add_info_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "info", "Print what a file holds (graph, map .yaml, run folder, TUM trajectory) as JSON");
  auto file = std::make_shared<std::string>();
  cmd->add_option("file", *file, "the file or run folder")->required();
  cmd->callback([file] { std::cout << io::describe_file(*file).dump(2) << '\n'; });
}

RFIDSLAM_REGISTER_COMMAND("", add_info_command);

}  // namespace
}  // namespace rfidslam::app
