mcdt_add_gtest(mcdt_sim_nodes_test
  SOURCES sim_world_test.cpp sim_ssd_test.cpp detector_noise_test.cpp link_test.cpp formation_test.cpp
  LIBRARIES mcdt_sim_world_nodes mcdt_sim_ssd_nodes mcdt_link_nodes mcdt_formation_nodes)

# End to end with the built plugins (MCDT_PLUGIN_DIR): they must be built first.
mcdt_add_gtest(mcdt_fleet_test SOURCES fleet_test.cpp)
add_dependencies(mcdt_fleet_test mcdt_sim_world mcdt_sim_ssd mcdt_link mcdt_formation mcdt_box_to_world
                 mcdt_ekf_decel mcdt_active_roi mcdt_full_frame mcdt_spbc mcdt_no_bias mcdt_sim_camera
                 mcdt_hog_people mcdt_demo mcdt_video_writer)
