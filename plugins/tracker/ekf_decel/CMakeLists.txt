# Node sources in a static library (linked into the plugin and into the unit tests),
# the plugin itself is only the registration.
add_library(mcdt_ekf_decel_nodes STATIC ekf_decel_node.cpp)
target_include_directories(mcdt_ekf_decel_nodes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mcdt_ekf_decel_nodes PUBLIC mcdt::sdk)
set_target_properties(mcdt_ekf_decel_nodes PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_options(mcdt_ekf_decel_nodes PRIVATE -Wall -Wextra)
mcdt_add_plugin(mcdt_ekf_decel SOURCES plugin.cpp LIBRARIES mcdt_ekf_decel_nodes)
