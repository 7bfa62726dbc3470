# Estimation: Kalman (Joseph), chi-square, decelerating model, consistency (NEES/NIS),
# out-of-sequence buffer, and the closed-loop active-ROI walk.
mcdt_add_gtest(estimation_kalman_test SOURCES kalman_test.cpp)
mcdt_add_gtest(estimation_decelerating_model_test SOURCES decelerating_model_test.cpp)
mcdt_add_gtest(estimation_consistency_test SOURCES consistency_test.cpp)
mcdt_add_gtest(estimation_oos_filter_test SOURCES oos_filter_test.cpp)
mcdt_add_gtest(estimation_roi_walk_test SOURCES roi_walk_test.cpp)
mcdt_add_gtest(estimation_ellipse_test SOURCES ellipse_test.cpp)
