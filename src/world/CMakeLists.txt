rfidslam_add_module(world
  SOURCES ray_cast.cpp queries.cpp grid_planner.cpp
  PUBLIC_DEPS rfidslam::core)
