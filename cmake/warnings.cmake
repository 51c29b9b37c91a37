# rfidslam::warnings: the warning flags every target of ours compiles with.
# GCC 12 reports false -Wrestrict (std::string concatenation) and -Wmaybe-uninitialized
# (Eigen fixed-size temporaries) at -O3, and -Wmissing-field-initializers on designated
# initializers (Config{.field = v}, which STYLE.md asks for); they are off so that -Werror
# stays meaningful. (The first two are GCC's own; clang, for the fuzzers, does not know them.)
add_library(rfidslam_warnings INTERFACE)
add_library(rfidslam::warnings ALIAS rfidslam_warnings)
target_compile_options(rfidslam_warnings INTERFACE -Wall -Wextra -Wpedantic -Wconversion
  -Wno-sign-conversion $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>
  -Wno-missing-field-initializers $<$<BOOL:${RFIDSLAM_WERROR}>:-Werror>)
