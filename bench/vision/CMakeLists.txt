# Per-frame cost of active ROI vs whole frame vs tiled, at 640x480 .. 7680x4320, with a
# fixed-cost stub detector and with hog_people; plus the ROI resize's interpolations.
# Figures: docs/results-vision.md.
mcdt_add_benchmark(mcdt_vision_bench SOURCES vision_bench.cpp LIBRARIES mcdt_hog_people_nodes)

# Recall of hog_people on rendered far persons (8-40 m) for active ROI / whole frame /
# tiled, with the cost per frame. A plain program (prints markdown tables); needs
# vtest.avi (Debian opencv-doc) for the person sprite. Figures: docs/results-vision.md.
add_executable(mcdt_recall_bench recall_bench.cpp)
target_link_libraries(mcdt_recall_bench PRIVATE mcdt::sdk mcdt_hog_people_nodes mcdt_progress)
set_target_properties(mcdt_recall_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# hog_people's box noise and detection chance on rendered frames (paper Table I layout),
# with eval::characterize_detector. A plain program; needs vtest.avi. Figures:
# docs/results-vision.md.
add_executable(mcdt_detector_noise detector_noise_bench.cpp)
target_link_libraries(mcdt_detector_noise PRIVATE mcdt::sdk mcdt_hog_people_nodes mcdt_progress)
set_target_properties(mcdt_detector_noise PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
