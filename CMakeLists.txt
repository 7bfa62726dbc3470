cmake_minimum_required(VERSION 3.22)
project(mcdt VERSION 0.1.0 LANGUAGES C CXX)  # C: the dds plugin's idlc-generated types

# MCDT SDK: multi-robot cooperative detection and tracking.
# One build: the SDK library and CLI, the plugins, examples, tests and benchmarks.

option(MCDT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MCDT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(MCDT_BUILD_EXAMPLES "Build the embedding examples" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Everything lands in one tree so the CLI finds in-tree plugins without installing.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(MCDT_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/lib/mcdt/plugins)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Boost 1.71 REQUIRED COMPONENTS filesystem)
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d dnn objdetect videoio imgcodecs)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)

include(McdtPlugin)

add_subdirectory(sdk)
add_subdirectory(plugins)

if(MCDT_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(MCDT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(MCDT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
