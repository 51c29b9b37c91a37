# io: files <-> types. Append new sources to the SOURCES list (one file per format).
rfidslam_add_module(io
  SOURCES
    atomic_file.cpp
    carmen.cpp
    file_info.cpp
    graph_io.cpp
    json_lines.cpp
    map_io.cpp
    metrics.cpp
    run_io.cpp
    sim_config_io.cpp
    text_reader.cpp
    tum_io.cpp
    world_io.cpp
    yaml_fields.cpp
  PUBLIC_DEPS rfidslam::core rfidslam::graph rfidslam::eval rfidslam::world nlohmann_json::nlohmann_json yaml-cpp
  PRIVATE_DEPS PkgConfig::CAIRO)
# carmen.cpp reads gzip-compressed CARMEN logs (zlib1g-dev).
find_package(ZLIB REQUIRED)
target_link_libraries(rfidslam_io PRIVATE ZLIB::ZLIB)
# sim_config_io.cpp reads simulated-robot configs (sim::RobotConfig).
target_link_libraries(rfidslam_io PUBLIC rfidslam::sim)
