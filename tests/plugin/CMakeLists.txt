add_subdirectory(plugins)

mcdt_add_gtest(mcdt_plugin_tests SOURCES plugin_host_test.cpp LIBRARIES ${CMAKE_DL_LIBS})
add_dependencies(mcdt_plugin_tests mcdt_test_plugins)
