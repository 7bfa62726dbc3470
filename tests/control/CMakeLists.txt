# Control: the box-constrained QP solver of the MPC formation controller.
mcdt_add_gtest(control_box_qp_test SOURCES box_qp_test.cpp)
mcdt_add_gtest(control_double_integrator_mpc_test SOURCES double_integrator_mpc_test.cpp)
# The formation_mpc plugin's node, alone (NodeRunner) and in closed loop with the
# simulated flight and person of sim_world.
mcdt_add_gtest(control_formation_mpc_test SOURCES formation_geometry_test.cpp formation_mpc_node_test.cpp
  LIBRARIES mcdt_formation_mpc_nodes)
mcdt_add_gtest(control_formation_mpc_closed_loop_test SOURCES formation_mpc_closed_loop_test.cpp
  LIBRARIES mcdt_formation_mpc_nodes mcdt_sim_world_nodes)
