rfidslam_add_test(io_tests
  SOURCES
    graph_io_test.cpp
    map_io_test.cpp
    run_io_test.cpp
    tum_io_test.cpp
    yaml_fields_test.cpp
  DEPS rfidslam::io PkgConfig::CAIRO)
