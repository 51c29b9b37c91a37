rfidslam_add_module(tracking
  SOURCES decision_tree.cpp pose_filter.cpp wheel_odometry.cpp slip_detector.cpp scan_matcher.cpp
          tracker.cpp track_trajectories.cpp
  PUBLIC_DEPS rfidslam::core)
