mcdt_add_benchmark(mcdt_fleet_bench SOURCES fleet_bench.cpp)
target_compile_definitions(mcdt_fleet_bench PRIVATE MCDT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
