rfidslam_add_test(tags_tests
  SOURCES tag_slam_test.cpp correction_test.cpp team_test.cpp laser_loops_test.cpp
  DEPS rfidslam::tags)
