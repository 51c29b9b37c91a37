#include "rfidslam/core/version.hpp"

namespace rfidslam {

const char* version() { return "0.1.0"; }

}  // namespace rfidslam
