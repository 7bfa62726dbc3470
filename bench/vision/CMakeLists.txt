# Per-frame cost of active ROI vs whole frame vs tiled, at 640x480 .. 7680x4320, with a
# fixed-cost stub detector and with hog_people; plus the ROI resize's interpolations.
# Figures: docs/results-vision.md.
mcdt_add_benchmark(mcdt_vision_bench SOURCES vision_bench.cpp LIBRARIES mcdt_hog_people_nodes)
