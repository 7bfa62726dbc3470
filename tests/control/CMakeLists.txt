# Control: the box-constrained QP solver of the MPC formation controller.
mcdt_add_gtest(control_box_qp_test SOURCES box_qp_test.cpp)
mcdt_add_gtest(control_double_integrator_mpc_test SOURCES double_integrator_mpc_test.cpp)
# The formation_mpc plugin's node, alone (NodeRunner) and in closed loop with the
# simulated flight and person of sim_world.
mcdt_add_gtest(control_formation_mpc_test SOURCES formation_geometry_test.cpp formation_mpc_node_test.cpp
  LIBRARIES mcdt_formation_mpc_nodes)
mcdt_add_gtest(control_formation_mpc_closed_loop_test SOURCES formation_mpc_closed_loop_test.cpp
  LIBRARIES mcdt_formation_mpc_nodes mcdt_sim_world_nodes)
# End to end with the built plugins: the fleet with formation_mpc swapped in by an
# overlay, and `mcdt eval`'s --overlay.
mcdt_add_gtest(control_formation_mpc_fleet_test SOURCES formation_mpc_fleet_test.cpp)
add_dependencies(control_formation_mpc_fleet_test mcdt_sim_world mcdt_sim_ssd mcdt_link mcdt_formation
                 mcdt_formation_mpc mcdt_box_to_world mcdt_ekf_decel mcdt_active_roi mcdt_full_frame mcdt_spbc
                 mcdt_no_bias)
