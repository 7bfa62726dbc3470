# mcdt_add_plugin(<target> SOURCES <src>... [LIBRARIES <lib>...] [NO_GNU_UNIQUE])
#
# Builds an MCDT plugin: a MODULE library with hidden visibility that links the SDK and
# lands in the plugin directory the CLI searches. Out-of-tree authors get the same helper
# from find_package(mcdt).
#
# NO_GNU_UNIQUE builds with -fno-gnu-unique so the library really unloads on dlclose
# (default GCC builds mark some symbols GNU-unique, which keeps libraries loaded and
# hides lifetime bugs).
function(mcdt_add_plugin target)
  cmake_parse_arguments(ARG "NO_GNU_UNIQUE" "OUTPUT_DIRECTORY" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "mcdt_add_plugin(${target}): SOURCES is required")
  endif()
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE mcdt::sdk ${ARG_LIBRARIES})
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(ARG_OUTPUT_DIRECTORY)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY})
  elseif(DEFINED MCDT_PLUGIN_OUTPUT_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${MCDT_PLUGIN_OUTPUT_DIR})
  endif()
  if(ARG_NO_GNU_UNIQUE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -fno-gnu-unique)
  endif()
  # Undefined symbols are errors at link time, not at dlopen time.
  if(NOT APPLE)
    target_link_options(${target} PRIVATE -Wl,--no-undefined)
  endif()
endfunction()
