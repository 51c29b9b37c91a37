# End-to-end tests of the rfidslam tool: cli_test.sh runs one case each (see the script).
set(cli_test ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh)
foreach(case version unknown_command draw draw_bad_input demo_report optimize optimize_bad_graph
    experiment_merge explore_plan_log track_normal_angle
    fingerprints_preset slam_tags_laser_loops)
  add_test(NAME app.${case} COMMAND bash ${cli_test} $<TARGET_FILE:rfidslam> ${case})
  set_tests_properties(app.${case} PROPERTIES LABELS app SKIP_RETURN_CODE 77 TIMEOUT 120)
endforeach()
# The demo runs every pipeline: 25 s plain, 70-90 s under ASan on 2 quiet cores, past 120 s when
# the cores are shared (session 8), so it gets more room than the other cases.
set_tests_properties(app.demo_report PROPERTIES TIMEOUT 300)
