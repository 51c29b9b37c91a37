# rfidslam::warnings: the warning flags every target of ours compiles with.
# GCC 12 reports false -Wrestrict (std::string concatenation) and -Wmaybe-uninitialized
# (Eigen fixed-size temporaries) at -O3; they are off so that -Werror stays meaningful.
add_library(rfidslam_warnings INTERFACE)
add_library(rfidslam::warnings ALIAS rfidslam_warnings)
target_compile_options(rfidslam_warnings INTERFACE -Wall -Wextra -Wpedantic -Wconversion
  -Wno-sign-conversion -Wno-restrict -Wno-maybe-uninitialized $<$<BOOL:${RFIDSLAM_WERROR}>:-Werror>)
