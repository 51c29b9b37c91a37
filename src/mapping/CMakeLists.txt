rfidslam_add_module(mapping
  SOURCES
    occupancy_grid.cpp
    map_builder.cpp
  PUBLIC_DEPS rfidslam::core)
