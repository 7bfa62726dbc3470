# Engine benchmarks: per-hop latency and throughput of a chain of trivial nodes, in both
# scheduling modes, with a count of heap allocations in steady state.
mcdt_add_benchmark(mcdt_engine_bench SOURCES engine_bench.cpp)
