# The progress line with the time left, shared by the tool, the long benches and its test.
add_library(mcdt_progress STATIC progress.cpp)
target_include_directories(mcdt_progress PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mcdt_progress PUBLIC mcdt::sdk PRIVATE fmt::fmt)
target_compile_options(mcdt_progress PRIVATE -Wall -Wextra)

# The `mcdt` command line tool: run, validate, plugins, inspect, eval.
add_executable(mcdt main.cpp eval_command.cpp report_command.cpp robot_command.cpp launch_command.cpp)
target_link_libraries(mcdt PRIVATE mcdt_progress mcdt::sdk CLI11::CLI11 fmt::fmt spdlog::spdlog)
target_compile_options(mcdt PRIVATE -Wall -Wextra)
