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
option(PURKINJE_BUILD_FUZZ "Build the libFuzzer targets (clang: the fuzz preset)" OFF)

include(GNUInstallDirs)
# One tree for the program and its plugins: bin/purkinje finds ../lib/purkinje/plugins.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(PURKINJE_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/lib/purkinje/plugins)
set(PURKINJE_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/purkinje/plugins)

add_compile_options(-Wall -Wextra -Wpedantic)

find_package(Threads REQUIRED)

# purkinje_add_controller_plugin(name sources...), shared with the installed SDK.
include(${PROJECT_SOURCE_DIR}/cmake/PurkinjePlugin.cmake)

add_subdirectory(rt_core)
add_subdirectory(hal)
add_subdirectory(plugins)
# Always: its arm configuration types need no Simbody; the Simbody arm only with the sim.
add_subdirectory(sim_simbody)
add_subdirectory(app)

if(PURKINJE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PURKINJE_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# The SDK, so a controller or a HAL backend builds out of tree: find_package(purkinje) gives
# purkinje::plugin_api, purkinje::hal_api and purkinje_add_controller_plugin (see
# examples/pd_gravity and examples/pendulum_hal). The program installs from app/, the plugins
# through purkinje_add_controller_plugin; nothing of the loop is installed.
include(CMakePackageConfigHelpers)
set(PURKINJE_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/purkinje)
install(DIRECTORY rt_core/types/include/ rt_core/plugin_api/include/ rt_core/hal_api/include/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS purkinje_types purkinje_plugin_api purkinje_hal_api EXPORT purkinjeTargets)
install(EXPORT purkinjeTargets NAMESPACE purkinje:: DESTINATION ${PURKINJE_CMAKE_INSTALL_DIR})
configure_package_config_file(cmake/purkinjeConfig.cmake.in ${PROJECT_BINARY_DIR}/purkinjeConfig.cmake
  INSTALL_DESTINATION ${PURKINJE_CMAKE_INSTALL_DIR}
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR PURKINJE_PLUGIN_INSTALL_DIR)
# 0.x: a minor release may change the plugin API (the loader checks the ABI number anyway).
write_basic_package_version_file(${PROJECT_BINARY_DIR}/purkinjeConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/purkinjeConfig.cmake ${PROJECT_BINARY_DIR}/purkinjeConfigVersion.cmake
  cmake/PurkinjePlugin.cmake DESTINATION ${PURKINJE_CMAKE_INSTALL_DIR})
