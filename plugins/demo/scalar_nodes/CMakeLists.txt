mcdt_add_plugin(mcdt_demo SOURCES counter_source.cpp gain.cpp scalar_printer.cpp plugin.cpp)
