// rfidslam: the command-line tool. Parses the subcommand, runs it, turns errors into one line
// and an exit code: 2 for usage, configuration and input-file problems, 1 for runtime failures.
#include <CLI/CLI.hpp>
#include <iostream>
#include <map>

#include "command.hpp"
#include "rfidslam/core/errors.hpp"
#include "rfidslam/core/version.hpp"

namespace rfidslam::app {

std::vector<Command>& registered_commands() {
  static std::vector<Command> commands;
  return commands;
}

namespace {

void add_commands(CLI::App& app) {
  std::map<std::string, CLI::App*> parents;
  for (const Command& command : registered_commands()) {
    if (command.parent.empty()) {
      command.add(app);
      continue;
    }
    CLI::App*& parent = parents[command.parent];
    if (parent == nullptr) {
      parent = app.add_subcommand(command.parent, command.parent + " subcommands");
      parent->require_subcommand(1);
    }
    command.add(*parent);
  }
}

}  // namespace
}  // namespace rfidslam::app

int main(int argc, char** argv) {
  CLI::App app{"rfidslam: SLAM and multi-robot exploration with RFID tags"};
  app.set_version_flag("--version", std::string("rfidslam ") + rfidslam::version());
  app.require_subcommand(1);
  rfidslam::app::add_commands(app);
  try {
    app.parse(argc, argv);
    return 0;
  } catch (const CLI::ParseError& e) {
    // --help and --version end "successfully"; every other parse error is a usage error.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const rfidslam::app::UsageError& e) {
    std::cerr << "rfidslam: " << e.what() << '\n';
    return 2;
  } catch (const rfidslam::ConfigError& e) {
    std::cerr << "rfidslam: " << e.what() << '\n';
    return 2;
  } catch (const rfidslam::IoError& e) {
    std::cerr << "rfidslam: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rfidslam: " << e.what() << '\n';
    return 1;
  }
}
