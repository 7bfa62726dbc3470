# Node library (STATIC, so tests can link the detector and its decoders) + the plugin.
add_library(mcdt_opencv_dnn_nodes STATIC opencv_dnn.cpp dnn_decoders.cpp dnn_runtime.cpp nanodet_decoder.cpp nanodet_model.cpp)
target_link_libraries(mcdt_opencv_dnn_nodes PUBLIC mcdt::sdk)
target_include_directories(mcdt_opencv_dnn_nodes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(mcdt_opencv_dnn_nodes PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
mcdt_add_plugin(mcdt_opencv_dnn SOURCES plugin.cpp LIBRARIES mcdt_opencv_dnn_nodes)
