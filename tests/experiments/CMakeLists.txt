rfidslam_add_test(experiments_tests
  SOURCES sweep_test.cpp tag_slam_pipeline_test.cpp vorst_test.cpp explore_demo_step_test.cpp
  DEPS rfidslam::experiments)
# Whole kleiner-fig3ab and kleiner-team runs with the slip detectors trained first.
rfidslam_add_test(experiments_slow_tests
  SOURCES kleiner_columns_slow_test.cpp kleiner_team_slow_test.cpp
  DEPS rfidslam::experiments)
