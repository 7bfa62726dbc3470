# The SDK library: engine, plugin host, YAML config, messages and the shared math.
# Sources are grouped by area under src/<area>/; public headers under include/mcdt/.
file(GLOB_RECURSE MCDT_SDK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(mcdt_sdk SHARED ${MCDT_SDK_SOURCES})
add_library(mcdt::sdk ALIAS mcdt_sdk)
target_include_directories(mcdt_sdk PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mcdt_sdk
  PUBLIC Eigen3::Eigen ${OpenCV_LIBS} Threads::Threads
  PRIVATE yaml-cpp Boost::filesystem fmt::fmt spdlog::spdlog ${CMAKE_DL_LIBS})
target_compile_definitions(mcdt_sdk PRIVATE MCDT_SDK_BUILDING
  MCDT_DEFAULT_PLUGIN_DIR="${MCDT_PLUGIN_OUTPUT_DIR}")
target_compile_options(mcdt_sdk PRIVATE -Wall -Wextra)
set_target_properties(mcdt_sdk PROPERTIES OUTPUT_NAME mcdt VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

configure_file(${CMAKE_CURRENT_SOURCE_DIR}/include/mcdt/version.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/include/mcdt/version.hpp @ONLY)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
