rfidslam_add_module(graph
  SOURCES pose_graph.cpp
  PUBLIC_DEPS rfidslam::core)
