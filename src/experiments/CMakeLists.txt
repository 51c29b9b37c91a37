rfidslam_add_module(experiments
  SOURCES sweep.cpp table.cpp registry.cpp
  PUBLIC_DEPS rfidslam::core
  PRIVATE_DEPS TBB::tbb nlohmann_json::nlohmann_json)
