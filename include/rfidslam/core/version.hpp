// The library's version string.
#pragma once

namespace rfidslam {

/// Version of rfidslam, e.g. "0.1.0".
const char* version();

}  // namespace rfidslam
