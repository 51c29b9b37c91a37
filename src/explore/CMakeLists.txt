rfidslam_add_module(explore
  SOURCES
    frontiers.cpp
    tag_memory.cpp
    tag_codec.cpp
    utility.cpp
    explore_config.cpp
    robot_explorer.cpp
    plan_log.cpp
    team_exploration.cpp
    replay.cpp
    fig3c.cpp
  PUBLIC_DEPS rfidslam::core rfidslam::world rfidslam::mapping)
