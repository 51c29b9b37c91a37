rfidslam_add_test(io_tests
  SOURCES
    atomic_file_test.cpp
    file_info_test.cpp
    graph_io_test.cpp
    map_io_test.cpp
    run_io_test.cpp
    tum_io_test.cpp
    yaml_fields_test.cpp
  DEPS rfidslam::io PkgConfig::CAIRO)
add_test(NAME io_cli_bad_input
  COMMAND ${CMAKE_COMMAND} -DRFIDSLAM=$<TARGET_FILE:rfidslam>
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_scratch -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cmake)
set_tests_properties(io_cli_bad_input PROPERTIES LABELS io_tests)
