rfidslam_add_module(world
  SOURCES ray_cast.cpp queries.cpp grid_planner.cpp placement.cpp generator.cpp from_map.cpp
  PUBLIC_DEPS rfidslam::core)
