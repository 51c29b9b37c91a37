// Terminal output of the tool: a progress bar shown only when stderr is a terminal.
#pragma once

#include "rfidslam/core/progress.hpp"

namespace rfidslam::app {

/// A ProgressFn that draws a one-line bar on stderr if it is a terminal, else does nothing.
ProgressFn terminal_progress();

}  // namespace rfidslam::app
