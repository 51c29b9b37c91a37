// Subcommand registry of the rfidslam tool: each *_command.cpp registers its subcommand with
// RFIDSLAM_REGISTER_COMMAND, so that main.cpp stays a few lines and commands stay apart.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace rfidslam::app {

/// One subcommand: `parent` is empty for a top-level command, else e.g. "slam".
struct Command {
  std::string parent;
  std::function<void(CLI::App& parent_app)> add;
};

/// Every registered command, in registration order.
std::vector<Command>& registered_commands();

struct CommandRegistration {
  explicit CommandRegistration(Command command) {
    registered_commands().push_back(std::move(command));
  }
};

/// A usage problem found after parsing (exits 2, like a CLI11 parse error).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace rfidslam::app

#define RFIDSLAM_CONCAT_INNER(a, b) a##b
#define RFIDSLAM_CONCAT(a, b) RFIDSLAM_CONCAT_INNER(a, b)
/// Registers a subcommand: RFIDSLAM_REGISTER_COMMAND("", add_info_command);
#define RFIDSLAM_REGISTER_COMMAND(parent, add_fn)                                  \
  static const ::rfidslam::app::CommandRegistration RFIDSLAM_CONCAT(kRegistration, \
                                                                    __LINE__)(     \
      ::rfidslam::app::Command{parent, add_fn})
