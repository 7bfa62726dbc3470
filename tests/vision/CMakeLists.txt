# Vision: ROI crop/resize and box mapping, NMS, tiling, the detector node adapter, the
# hog_people / opencv_dnn detectors, the tiled ROI policy and the video source.

# --- test data, made at build time into the build tree (nothing binary committed) ------
# Tiny ONNX detectors from Debian's python3-onnx (scripts/install-deps.sh). Prefer the
# system interpreter: a pyenv/venv python usually lacks the Debian onnx module.
find_program(MCDT_VISION_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT MCDT_VISION_PYTHON)
  find_program(MCDT_VISION_PYTHON NAMES python3)
endif()
set(_have_onnx OFF)
if(MCDT_VISION_PYTHON)
  execute_process(COMMAND ${MCDT_VISION_PYTHON} -c "import onnx, numpy"
                  RESULT_VARIABLE _onnx_rc OUTPUT_QUIET ERROR_QUIET)
  if(_onnx_rc EQUAL 0)
    set(_have_onnx ON)
  endif()
endif()
set(_models_dir ${CMAKE_CURRENT_BINARY_DIR}/models)
set(_models ${_models_dir}/ssd_test.onnx ${_models_dir}/yolov5_test.onnx
            ${_models_dir}/yolov8_test.onnx ${_models_dir}/wrong_shape.onnx ${_models_dir}/nanodet_test.onnx)
if(_have_onnx)
  add_custom_command(OUTPUT ${_models}
    COMMAND ${MCDT_VISION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/make_test_models.py ${_models_dir}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/make_test_models.py
    COMMENT "Generating the ONNX test detectors")
  add_custom_target(mcdt_vision_test_models DEPENDS ${_models})
else()
  message(STATUS "tests/vision: python3 with onnx + numpy not found (apt install python3-onnx python3-numpy); "
                 "the opencv_dnn model tests will be skipped")
  add_custom_target(mcdt_vision_test_models)
endif()

# OpenCV's sample pedestrian video (Debian opencv-doc), plain or gzip-compressed.
set(_vtest_dir /usr/share/doc/opencv-doc/examples/data)
set(_vtest "")
if(EXISTS ${_vtest_dir}/vtest.avi)
  set(_vtest ${_vtest_dir}/vtest.avi)
  add_custom_target(mcdt_vision_vtest)
elseif(EXISTS ${_vtest_dir}/vtest.avi.gz)
  set(_vtest ${CMAKE_CURRENT_BINARY_DIR}/data/vtest.avi)
  add_custom_command(OUTPUT ${_vtest}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/data
    COMMAND sh -c "gzip -dc '${_vtest_dir}/vtest.avi.gz' > '${_vtest}'"
    DEPENDS ${_vtest_dir}/vtest.avi.gz
    COMMENT "Decompressing vtest.avi")
  add_custom_target(mcdt_vision_vtest DEPENDS ${_vtest})
else()
  message(STATUS "tests/vision: vtest.avi not found (apt install opencv-doc); the video/HOG tests will be skipped")
  add_custom_target(mcdt_vision_vtest)
endif()

mcdt_add_gtest(vision_roi_crop_test SOURCES roi_crop_test.cpp detector_node_test.cpp tiled_test.cpp
  LIBRARIES mcdt_tiled_nodes)
mcdt_add_gtest(vision_opencv_dnn_test SOURCES opencv_dnn_test.cpp nanodet_decoder_test.cpp LIBRARIES mcdt_opencv_dnn_nodes)
target_compile_definitions(vision_opencv_dnn_test PRIVATE MCDT_VISION_MODELS_DIR="${_models_dir}"
  MCDT_VISION_HAVE_MODELS=$<BOOL:${_have_onnx}>)
add_dependencies(vision_opencv_dnn_test mcdt_vision_test_models)
mcdt_add_gtest(vision_video_hog_test SOURCES hog_people_test.cpp video_source_test.cpp
  LIBRARIES mcdt_hog_people_nodes mcdt_video_nodes)
target_compile_definitions(vision_video_hog_test PRIVATE MCDT_VTEST_AVI="${_vtest}")
add_dependencies(vision_video_hog_test mcdt_vision_vtest)

# The scene renderer (sdk/include/mcdt/vision/render.hpp) and hog_people on rendered frames.
mcdt_add_gtest(vision_render_test SOURCES render_test.cpp LIBRARIES mcdt_hog_people_nodes mcdt_sim_camera_nodes)
target_compile_definitions(vision_render_test PRIVATE MCDT_VTEST_AVI="${_vtest}")
add_dependencies(vision_render_test mcdt_vision_vtest)

# NanoDet-m on real images (the model comes from scripts/fetch_nanodet.sh; skipped without it).
mcdt_add_gtest(vision_nanodet_test SOURCES nanodet_test.cpp LIBRARIES mcdt_opencv_dnn_nodes)
target_compile_definitions(vision_nanodet_test PRIVATE MCDT_VTEST_AVI="${_vtest}" MCDT_OPENCV_DATA="${_vtest_dir}"
  MCDT_PYTHON="${MCDT_VISION_PYTHON}" MCDT_TFJS_EVAL="${PROJECT_SOURCE_DIR}/scripts/nanodet/tfjs_graph.py")
add_dependencies(vision_nanodet_test mcdt_vision_vtest)
