rfidslam_add_test(explore_tests
  SOURCES
    frontiers_test.cpp
    tag_memory_test.cpp
    tag_codec_test.cpp
    team_exploration_test.cpp
    robot_explorer_test.cpp
  DEPS rfidslam::explore)
