rfidslam_add_test(graph_tests
  SOURCES edge_errors_test.cpp graph_check_test.cpp optimizer_test.cpp linear_solve_test.cpp
          block_cholesky_test.cpp
          marginals_test.cpp dataset_test.cpp initialization_test.cpp
  DEPS rfidslam::graph rfidslam::io)
rfidslam_add_test(graph_slow_tests
  SOURCES dataset_slow_test.cpp
  DEPS rfidslam::graph rfidslam::io)
