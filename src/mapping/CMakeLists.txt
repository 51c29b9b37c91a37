rfidslam_add_module(mapping
  SOURCES
    occupancy_grid.cpp
  PUBLIC_DEPS rfidslam::core)
