# Geometry: frames, camera model, box -> world measurement, the box as an image-space
# measurement, back-projection, active ROI, search windows.
mcdt_add_gtest(geometry_frames_camera_test SOURCES frames_camera_test.cpp)
mcdt_add_gtest(geometry_box_measurement_test SOURCES box_measurement_test.cpp)
mcdt_add_gtest(geometry_back_projection_test SOURCES back_projection_test.cpp)
mcdt_add_gtest(geometry_active_roi_test SOURCES active_roi_test.cpp)
mcdt_add_gtest(geometry_box_observation_test SOURCES box_observation_test.cpp)
mcdt_add_gtest(geometry_search_windows_test SOURCES search_windows_test.cpp)
