# Control: the box-constrained QP solver of the MPC formation controller.
mcdt_add_gtest(control_box_qp_test SOURCES box_qp_test.cpp)
mcdt_add_gtest(control_double_integrator_mpc_test SOURCES double_integrator_mpc_test.cpp)
