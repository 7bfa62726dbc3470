include(GoogleTest)

# mcdt_add_gtest(<name> SOURCES <src>... [LIBRARIES <lib>...])
# One GoogleTest executable, registered with ctest test by test.
function(mcdt_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE mcdt::sdk GTest::gtest GTest::gtest_main ${ARG_LIBRARIES})
  target_compile_definitions(${name} PRIVATE
    MCDT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    MCDT_PLUGIN_DIR="${MCDT_PLUGIN_OUTPUT_DIR}"
    MCDT_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/lib/mcdt/test_plugins"
    MCDT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# Each suite lives in tests/<area>/ with its own CMakeLists.txt.
file(GLOB _test_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT _test_lists)
foreach(_list ${_test_lists})
  get_filename_component(_dir ${_list} DIRECTORY)
  add_subdirectory(${_dir})
endforeach()

# Issue 9's size rule as a test: no file in sdk/src over 500 lines, no function in
# sdk/src/config or sdk/src/engine over 80 (scripts/check_sizes.py says how it counts).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME SourceSizes.SdkFilesAndFunctionsWithinLimits
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_sizes.py
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()
