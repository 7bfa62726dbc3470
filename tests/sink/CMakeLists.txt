# Sink plugins through mcdt::testing::NodeRunner.
mcdt_add_gtest(test_video_writer SOURCES video_writer_test.cpp LIBRARIES mcdt_video_writer_nodes)
