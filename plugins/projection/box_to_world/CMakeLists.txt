# Node sources in a static library (linked into the plugin and into the unit tests),
# the plugin itself is only the registration.
add_library(mcdt_box_to_world_nodes STATIC box_to_world_node.cpp)
target_include_directories(mcdt_box_to_world_nodes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mcdt_box_to_world_nodes PUBLIC mcdt::sdk)
set_target_properties(mcdt_box_to_world_nodes PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_options(mcdt_box_to_world_nodes PRIVATE -Wall -Wextra)
mcdt_add_plugin(mcdt_box_to_world SOURCES plugin.cpp LIBRARIES mcdt_box_to_world_nodes)
