rfidslam_add_module(sim
  SOURCES skid_steer.cpp odometry_noise.cpp robot_config.cpp uhf_model.cpp uhf_calibration.cpp
          tag_index.cpp sensors.cpp robot_sim.cpp simulation.cpp odometry_error.cpp
          tour.cpp scenario.cpp
  PUBLIC_DEPS rfidslam::core rfidslam::world)
