rfidslam_add_module(eval
  SOURCES error_stats.cpp trajectory.cpp alignment.cpp ate.cpp relation_error.cpp nees.cpp
  PUBLIC_DEPS rfidslam::core)
