rfidslam_add_test(tracking_tests
  SOURCES decision_tree_test.cpp pose_filter_test.cpp slip_detector_test.cpp
          scan_matcher_test.cpp tracker_test.cpp
  DEPS rfidslam::tracking)
# The readers of real laser logs (io/carmen.hpp) belong to the tracking work.
rfidslam_add_test(tracking_io_tests
  SOURCES carmen_test.cpp
  DEPS rfidslam::io)
