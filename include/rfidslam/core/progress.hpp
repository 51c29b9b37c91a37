// Progress reporting from long library calls: the library calls it, the tool decides how
// (or whether) to show it. Library code never prints.
#pragma once

#include <cstddef>
#include <functional>
#include <string_view>

namespace rfidslam {

/// Called with the work done so far, the total (0 when unknown) and what is being done.
using ProgressFn = std::function<void(std::size_t done, std::size_t total, std::string_view what)>;

}  // namespace rfidslam
