rfidslam_add_test(io_tests
  SOURCES
    graph_io_test.cpp
  DEPS rfidslam::io)
