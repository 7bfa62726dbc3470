# Runs the built `mcdt` binary on small files; uses the demo plugins (plugins/demo).
mcdt_add_gtest(mcdt_cli_tests SOURCES cli_test.cpp)
target_compile_definitions(mcdt_cli_tests PRIVATE MCDT_CLI_PATH="$<TARGET_FILE:mcdt>")
add_dependencies(mcdt_cli_tests mcdt mcdt_demo mcdt_test_plugins)

# The CLI's own helpers, compiled in (the tool is not a library).
mcdt_add_gtest(mcdt_cli_progress_test SOURCES progress_test.cpp ${PROJECT_SOURCE_DIR}/sdk/cli/progress.cpp)
target_include_directories(mcdt_cli_progress_test PRIVATE ${PROJECT_SOURCE_DIR}/sdk/cli)
target_link_libraries(mcdt_cli_progress_test PRIVATE fmt::fmt)  # and mcdt::sdk, from mcdt_add_gtest
