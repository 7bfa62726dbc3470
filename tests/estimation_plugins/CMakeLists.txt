# Unit and closed-loop tests of the estimation plugins, through mcdt::testing::NodeRunner.
set(_plugin_nodes mcdt_box_to_world_nodes mcdt_ekf_decel_nodes mcdt_active_roi_nodes
    mcdt_full_frame_nodes mcdt_fixed_crop_nodes mcdt_spbc_nodes mcdt_no_bias_nodes)
mcdt_add_gtest(test_box_to_world_node SOURCES box_to_world_node_test.cpp LIBRARIES ${_plugin_nodes})
mcdt_add_gtest(test_ekf_decel_node SOURCES ekf_decel_node_test.cpp LIBRARIES ${_plugin_nodes})
mcdt_add_gtest(test_roi_policy_nodes SOURCES roi_policy_test.cpp LIBRARIES ${_plugin_nodes})
mcdt_add_gtest(test_spbc SOURCES spbc_test.cpp LIBRARIES ${_plugin_nodes})
mcdt_add_gtest(test_node_runner SOURCES node_runner_test.cpp LIBRARIES ${_plugin_nodes})
mcdt_add_gtest(test_track_lifecycle_node SOURCES track_lifecycle_node_test.cpp LIBRARIES ${_plugin_nodes})
mcdt_add_gtest(test_search_roi SOURCES search_roi_test.cpp LIBRARIES ${_plugin_nodes})
