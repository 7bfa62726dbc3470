# The `mcdt` command line tool: run, validate, plugins, inspect, eval.
add_executable(mcdt main.cpp eval_command.cpp robot_command.cpp launch_command.cpp)
target_link_libraries(mcdt PRIVATE mcdt::sdk CLI11::CLI11 fmt::fmt spdlog::spdlog)
target_compile_options(mcdt PRIVATE -Wall -Wextra)
