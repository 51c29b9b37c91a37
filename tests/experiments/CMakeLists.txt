rfidslam_add_test(experiments_tests
  SOURCES sweep_test.cpp tag_slam_pipeline_test.cpp vorst_test.cpp explore_demo_step_test.cpp
  DEPS rfidslam::experiments)
