# Node sources in a static library (linked into the plugin and into the unit tests),
# the plugin itself is only the registration.
add_library(mcdt_spbc_nodes STATIC spbc_node.cpp)
target_include_directories(mcdt_spbc_nodes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mcdt_spbc_nodes PUBLIC mcdt::sdk)
set_target_properties(mcdt_spbc_nodes PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_options(mcdt_spbc_nodes PRIVATE -Wall -Wextra)
mcdt_add_plugin(mcdt_spbc SOURCES plugin.cpp LIBRARIES mcdt_spbc_nodes)
