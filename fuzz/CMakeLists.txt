# One libFuzzer executable per fuzz/fuzz_<parser>.cpp (clang only; see scripts/fuzz.sh).
# Each links the modules whose headers it includes ("rfidslam/<module>/..."), and through them
# their dependencies, so that building one fuzzer does not build every module.
file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(source IN LISTS fuzz_sources)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  file(STRINGS ${source} include_lines REGEX "#include \"rfidslam/[a-z_]+/")
  foreach(line IN LISTS include_lines)
    string(REGEX MATCH "rfidslam/([a-z_]+)/" unused "${line}")
    if(TARGET rfidslam_${CMAKE_MATCH_1})
      target_link_libraries(${name} PRIVATE rfidslam::${CMAKE_MATCH_1})
    endif()
  endforeach()
endforeach()
