# viz: pictures (maps, plots) with Cairo, and HTML reports. Sources in src/viz; canvas.hpp is
# internal.
rfidslam_add_module(viz
  SOURCES color.cpp canvas.cpp map_scene.cpp map_render.cpp plot.cpp report.cpp
  PUBLIC_DEPS rfidslam::core rfidslam::graph rfidslam::world
  PRIVATE_DEPS rfidslam::io PkgConfig::CAIRO)
