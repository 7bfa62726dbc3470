# Shared SDK math: measurement with covariance, back-projection, ROI, EKF, OOS buffer.
mcdt_add_benchmark(mcdt_math_bench SOURCES math_bench.cpp)
