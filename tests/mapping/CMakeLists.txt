rfidslam_add_test(mapping_tests
  SOURCES
    occupancy_grid_test.cpp
    map_builder_test.cpp
  DEPS rfidslam::mapping)
