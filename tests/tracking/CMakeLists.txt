rfidslam_add_test(tracking_tests
  SOURCES decision_tree_test.cpp pose_filter_test.cpp slip_detector_test.cpp
          scan_matcher_test.cpp tracker_test.cpp
  DEPS rfidslam::tracking)
# Scenario tests on simulated runs (the library itself does not depend on the simulator).
rfidslam_add_test(tracking_sim_tests
  SOURCES simulated_drift_test.cpp
  DEPS rfidslam::tracking rfidslam::sim rfidslam::world rfidslam::experiments)
# The readers of real laser logs (io/carmen.hpp) belong to the tracking work.
rfidslam_add_test(tracking_io_tests
  SOURCES carmen_test.cpp
  DEPS rfidslam::io)
