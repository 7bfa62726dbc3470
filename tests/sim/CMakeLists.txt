mcdt_add_gtest(mcdt_sim_nodes_test
  SOURCES sim_world_test.cpp sim_ssd_test.cpp link_test.cpp formation_test.cpp
  LIBRARIES mcdt_sim_world_nodes mcdt_sim_ssd_nodes mcdt_link_nodes mcdt_formation_nodes)
