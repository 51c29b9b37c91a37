rfidslam_add_test(eval_tests
  SOURCES error_stats_test.cpp trajectory_test.cpp alignment_test.cpp ate_test.cpp
          relation_error_test.cpp nees_test.cpp
  DEPS rfidslam::eval)
