# Runs the built `mcdt` binary on small files; uses the demo plugins (plugins/demo).
mcdt_add_gtest(mcdt_cli_tests SOURCES cli_test.cpp)
target_compile_definitions(mcdt_cli_tests PRIVATE MCDT_CLI_PATH="$<TARGET_FILE:mcdt>")
add_dependencies(mcdt_cli_tests mcdt mcdt_demo mcdt_test_plugins)

# The progress line (sdk/cli/progress.cpp).
mcdt_add_gtest(mcdt_cli_progress_test SOURCES progress_test.cpp LIBRARIES mcdt_progress)
