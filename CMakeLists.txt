cmake_minimum_required(VERSION 3.22)
# C as well as C++: Cyclone's idlc generates C sources (a CXX-only project drops them).
project(purkinje VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PURKINJE_BUILD_SIM "Build the Simbody arm (needs Simbody, urdfdom)" ON)
option(PURKINJE_BUILD_TESTS "Build the tests" ON)
option(PURKINJE_BUILD_BENCH "Build the Google Benchmark targets" ON)

include(GNUInstallDirs)
# One tree for the program and its plugins: bin/purkinje finds ../lib/purkinje/plugins.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(PURKINJE_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/lib/purkinje/plugins)
set(PURKINJE_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/purkinje/plugins)

add_compile_options(-Wall -Wextra -Wpedantic)

find_package(Threads REQUIRED)

# Adds a controller plugin: a MODULE library named purkinje_<name> in the plugin dir.
function(purkinje_add_controller_plugin name)
  add_library(purkinje_controller_${name} MODULE ${ARGN})
  target_link_libraries(purkinje_controller_${name} PRIVATE purkinje::plugin_api)
  set_target_properties(purkinje_controller_${name} PROPERTIES
    OUTPUT_NAME ${name} PREFIX "libpurkinje_"
    LIBRARY_OUTPUT_DIRECTORY ${PURKINJE_PLUGIN_OUTPUT_DIR}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  install(TARGETS purkinje_controller_${name} LIBRARY DESTINATION ${PURKINJE_PLUGIN_INSTALL_DIR})
endfunction()

add_subdirectory(rt_core)
add_subdirectory(hal)
add_subdirectory(plugins)
if(PURKINJE_BUILD_SIM)
  add_subdirectory(sim_simbody)
endif()
add_subdirectory(app)

if(PURKINJE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
