# Node sources in a static library (linked into the plugin and into the unit tests),
# the plugin itself is only the registration.
add_library(mcdt_active_roi_nodes STATIC active_roi_node.cpp search_cycle.cpp)
target_include_directories(mcdt_active_roi_nodes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mcdt_active_roi_nodes PUBLIC mcdt::sdk)
set_target_properties(mcdt_active_roi_nodes PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_options(mcdt_active_roi_nodes PRIVATE -Wall -Wextra)
mcdt_add_plugin(mcdt_active_roi SOURCES plugin.cpp LIBRARIES mcdt_active_roi_nodes)
