# rfidslam::warnings: the warning flags every target of ours compiles with.
add_library(rfidslam_warnings INTERFACE)
add_library(rfidslam::warnings ALIAS rfidslam_warnings)
target_compile_options(rfidslam_warnings INTERFACE -Wall -Wextra -Wpedantic -Wconversion
  -Wno-sign-conversion $<$<BOOL:${RFIDSLAM_WERROR}>:-Werror>)
