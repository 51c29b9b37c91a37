rfidslam_add_test(sim_tests
  SOURCES skid_steer_test.cpp robot_config_test.cpp uhf_model_test.cpp tag_index_test.cpp
          sensors_test.cpp simulation_test.cpp tour_test.cpp
  DEPS rfidslam::sim)
# The robot config YAML lives in io (file formats); its tests sit with the sim tests.
rfidslam_add_test(sim_io_tests
  SOURCES sim_config_io_test.cpp
  DEPS rfidslam::io)
