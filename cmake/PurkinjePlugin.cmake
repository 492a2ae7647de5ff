# purkinje_add_controller_plugin(<name> <source>...)
#
# Builds a controller plugin: the MODULE library libpurkinje_<name>.so (target
# purkinje_controller_<name>) against purkinje::plugin_api alone, with hidden visibility so
# only the PURKINJE_CONTROLLER_PLUGIN entry points are exported, and installs it where the
# program looks (<prefix>/<libdir>/purkinje/plugins). The same file serves the source tree and
# the installed package (find_package(purkinje)). Optional, set before the call:
#   PURKINJE_PLUGIN_OUTPUT_DIR   build-tree folder of the .so (default: the target's own)
#   PURKINJE_PLUGIN_INSTALL_DIR  install folder, relative to the prefix
include_guard(GLOBAL)
include(GNUInstallDirs)

function(purkinje_add_controller_plugin name)
  if(NOT ARGN)
    message(FATAL_ERROR "purkinje_add_controller_plugin(${name}): expected one or more source files after the name")
  endif()
  if(NOT TARGET purkinje::plugin_api)
    message(FATAL_ERROR "purkinje_add_controller_plugin(${name}): no target purkinje::plugin_api; "
                        "call find_package(purkinje REQUIRED) first")
  endif()
  set(target purkinje_controller_${name})
  add_library(${target} MODULE ${ARGN})
  target_link_libraries(${target} PRIVATE purkinje::plugin_api)
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME ${name} PREFIX "libpurkinje_"
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  if(PURKINJE_PLUGIN_OUTPUT_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PURKINJE_PLUGIN_OUTPUT_DIR})
  endif()
  set(destination ${CMAKE_INSTALL_LIBDIR}/purkinje/plugins)
  if(PURKINJE_PLUGIN_INSTALL_DIR)
    set(destination ${PURKINJE_PLUGIN_INSTALL_DIR})
  endif()
  install(TARGETS ${target} LIBRARY DESTINATION ${destination})
endfunction()
