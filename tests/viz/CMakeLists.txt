rfidslam_add_test(viz_tests
  SOURCES viz_test_support.cpp map_render_test.cpp map_scene_test.cpp plot_test.cpp report_test.cpp
          demo_test.cpp
  DEPS rfidslam::viz PkgConfig::CAIRO)
