rfidslam_add_test(world_tests
  SOURCES ray_cast_test.cpp queries_test.cpp grid_planner_test.cpp generator_test.cpp
          from_map_test.cpp
  DEPS rfidslam::world)
# World files need io; built once io exists.
if(TARGET rfidslam_io)
  rfidslam_add_test(world_io_tests
    SOURCES world_io_test.cpp
    DEPS rfidslam::world rfidslam::io)
endif()
