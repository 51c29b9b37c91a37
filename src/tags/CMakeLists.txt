rfidslam_add_module(tags
  SOURCES tag_graph.cpp correction.cpp tag_slam.cpp team.cpp routes.cpp laser_loops.cpp
  PUBLIC_DEPS rfidslam::core rfidslam::graph rfidslam::tracking)
