# Optional: built only when Eclipse Cyclone DDS (Debian: cyclonedds-dev, cyclonedds-tools
# for idlc) is installed; without it the rest of the SDK builds and tests as before.
find_package(CycloneDDS QUIET)
find_program(MCDT_IDLC idlc)
if(NOT CycloneDDS_FOUND OR NOT MCDT_IDLC)
  message(STATUS "dds transport: Cyclone DDS (cyclonedds-dev + cyclonedds-tools) not found; skipped")
  return()
endif()
message(STATUS "dds transport: Cyclone DDS ${CycloneDDS_VERSION} found; building the dds plugin")
idlc_generate(TARGET mcdt_dds_wire FILES mcdt_wire.idl DEFAULT_EXTENSIBILITY final)
add_library(mcdt_dds_nodes STATIC wire_codec.cpp dds_endpoint.cpp bridge_stats.cpp dds_bridge_node.cpp)
target_link_libraries(mcdt_dds_nodes PUBLIC mcdt::sdk mcdt_dds_wire CycloneDDS::ddsc fmt::fmt)
target_include_directories(mcdt_dds_nodes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(mcdt_dds_nodes PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                                                POSITION_INDEPENDENT_CODE ON)
set_target_properties(mcdt_dds_wire PROPERTIES POSITION_INDEPENDENT_CODE ON)
mcdt_add_plugin(mcdt_dds SOURCES plugin.cpp LIBRARIES mcdt_dds_nodes)
