# Every plugin lives in plugins/<kind>/<name>/ with its own CMakeLists.txt.
file(GLOB _plugin_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*/CMakeLists.txt)
list(SORT _plugin_lists)
foreach(_list ${_plugin_lists})
  get_filename_component(_dir ${_list} DIRECTORY)
  add_subdirectory(${_dir})
endforeach()
