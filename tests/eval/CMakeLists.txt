# The evaluation report: maps, HTML, and (end to end, with the built `mcdt` and plugins)
# the report of a short `mcdt eval` checked in headless Chromium.
mcdt_add_gtest(test_eval_report SOURCES map_plot_test.cpp report_test.cpp)
mcdt_add_gtest(test_eval_report_browser SOURCES report_browser_test.cpp)
target_compile_definitions(test_eval_report_browser PRIVATE MCDT_CLI_PATH="$<TARGET_FILE:mcdt>")
add_dependencies(test_eval_report_browser mcdt mcdt_sim_world mcdt_sim_ssd mcdt_link mcdt_formation
                 mcdt_box_to_world mcdt_ekf_decel mcdt_active_roi mcdt_full_frame mcdt_spbc mcdt_no_bias
                 mcdt_track_score mcdt_demo)
