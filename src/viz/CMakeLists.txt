# viz: pictures (maps, plots) with Cairo, and HTML reports. Sources in src/viz; canvas.hpp is
# internal.
rfidslam_add_module(viz
  SOURCES color.cpp canvas.cpp map_scene.cpp map_render.cpp plot.cpp report.cpp demo.cpp
  PUBLIC_DEPS rfidslam::core rfidslam::graph rfidslam::world nlohmann_json::nlohmann_json
  PRIVATE_DEPS rfidslam::io PkgConfig::CAIRO)
