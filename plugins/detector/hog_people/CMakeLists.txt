# Node library (STATIC, so tests and benchmarks can link the detector class) + the plugin.
add_library(mcdt_hog_people_nodes STATIC hog_people.cpp)
target_link_libraries(mcdt_hog_people_nodes PUBLIC mcdt::sdk)
target_include_directories(mcdt_hog_people_nodes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(mcdt_hog_people_nodes PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
mcdt_add_plugin(mcdt_hog_people SOURCES plugin.cpp LIBRARIES mcdt_hog_people_nodes)
