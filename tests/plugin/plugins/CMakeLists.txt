# Test plugins for tests/plugin: one good library and one for each way a library can be
# refused. They land in build/lib/mcdt/test_plugins, never in the real plugin directory.
set(_dir ${CMAKE_BINARY_DIR}/lib/mcdt/test_plugins)

mcdt_add_plugin(mcdt_test_good SOURCES good_plugin.cpp OUTPUT_DIRECTORY ${_dir})
mcdt_add_plugin(mcdt_test_dup SOURCES dup_plugin.cpp OUTPUT_DIRECTORY ${_dir})
mcdt_add_plugin(mcdt_test_throwing_manifest SOURCES throwing_manifest.cpp OUTPUT_DIRECTORY ${_dir})
mcdt_add_plugin(mcdt_test_unload SOURCES unload_plugin.cpp OUTPUT_DIRECTORY ${_dir} NO_GNU_UNIQUE)

# Hand-made headers: one source, a different lie each.
mcdt_add_plugin(mcdt_test_abi999 SOURCES handmade_header.cpp OUTPUT_DIRECTORY ${_dir})
target_compile_definitions(mcdt_test_abi999 PRIVATE TEST_ABI=999)
mcdt_add_plugin(mcdt_test_sdk_major SOURCES handmade_header.cpp OUTPUT_DIRECTORY ${_dir})
target_compile_definitions(mcdt_test_sdk_major PRIVATE TEST_SDK_MAJOR_DELTA=1)
mcdt_add_plugin(mcdt_test_sdk_minor SOURCES handmade_header.cpp OUTPUT_DIRECTORY ${_dir})
target_compile_definitions(mcdt_test_sdk_minor PRIVATE TEST_SDK_MINOR_DELTA=1)
mcdt_add_plugin(mcdt_test_toolchain SOURCES handmade_header.cpp OUTPUT_DIRECTORY ${_dir})
target_compile_definitions(mcdt_test_toolchain PRIVATE TEST_ALIEN_TOOLCHAIN=1)

# A shared library without the MCDT header symbol.
add_library(mcdt_test_not_a_plugin MODULE not_a_plugin.cpp)
set_target_properties(mcdt_test_not_a_plugin PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${_dir})

# A plugin whose dependency cannot be found at dlopen time (no RPATH to it).
add_library(mcdt_test_dep SHARED dep.cpp)
set_target_properties(mcdt_test_dep PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${_dir}/deps)
mcdt_add_plugin(mcdt_test_needs_dep SOURCES needs_dep.cpp LIBRARIES mcdt_test_dep OUTPUT_DIRECTORY ${_dir})
set_target_properties(mcdt_test_needs_dep PROPERTIES SKIP_BUILD_RPATH TRUE)

add_custom_target(mcdt_test_plugins DEPENDS
  mcdt_test_good mcdt_test_dup mcdt_test_throwing_manifest mcdt_test_unload mcdt_test_abi999
  mcdt_test_sdk_major mcdt_test_sdk_minor mcdt_test_toolchain mcdt_test_not_a_plugin mcdt_test_needs_dep)
