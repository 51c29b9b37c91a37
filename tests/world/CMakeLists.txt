rfidslam_add_test(world_tests
  SOURCES ray_cast_test.cpp queries_test.cpp grid_planner_test.cpp generator_test.cpp from_map_test.cpp
  DEPS rfidslam::world)
