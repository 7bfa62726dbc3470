if(NOT TARGET mcdt_dds_nodes)
  return()  # Cyclone DDS is optional
endif()
mcdt_add_benchmark(mcdt_dds_bench SOURCES dds_bench.cpp LIBRARIES mcdt_dds_nodes)
