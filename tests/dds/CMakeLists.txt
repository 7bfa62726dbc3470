# The dds transport's tests: only when the plugin is built (Cyclone DDS is optional).
if(NOT TARGET mcdt_dds_nodes)
  message(STATUS "dds tests: skipped (no Cyclone DDS)")
  return()
endif()
mcdt_add_gtest(mcdt_dds_codec_test SOURCES wire_codec_test.cpp LIBRARIES mcdt_dds_nodes)
mcdt_add_gtest(mcdt_dds_bridge_test SOURCES bridge_test.cpp LIBRARIES mcdt_dds_nodes)
