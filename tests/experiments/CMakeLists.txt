rfidslam_add_test(experiments_tests
  SOURCES sweep_test.cpp
  DEPS rfidslam::experiments)
