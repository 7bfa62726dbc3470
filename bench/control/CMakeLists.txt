# The formation MPC: one axis's QP (the Eigen projected-Newton solver, and NLopt's
# gradient methods on the same problem when NLopt is installed), and a whole control
# cycle of formation_mpc with 1, 3 and 8 robots' repulsion terms.
mcdt_add_benchmark(mcdt_control_bench SOURCES control_bench.cpp LIBRARIES mcdt_formation_mpc_nodes)
find_package(NLopt QUIET)
if(NLopt_FOUND)
  target_link_libraries(mcdt_control_bench PRIVATE NLopt::nlopt)
  target_compile_definitions(mcdt_control_bench PRIVATE MCDT_HAVE_NLOPT=1)
endif()
# Not a Google Benchmark: the issue-13 random-walk study over seeds (docs/results.md).
mcdt_add_benchmark(mcdt_formation_study SOURCES formation_study.cpp)
target_compile_definitions(mcdt_formation_study PRIVATE MCDT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
