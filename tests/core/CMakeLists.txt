rfidslam_add_test(core_tests
  SOURCES pose2_test.cpp gaussian_test.cpp
  DEPS rfidslam::core)
