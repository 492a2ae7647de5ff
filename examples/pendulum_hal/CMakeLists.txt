# An out-of-tree HAL backend: it needs only the installed purkinje SDK (purkinje::hal_api).
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<purkinje prefix> && cmake --build build
cmake_minimum_required(VERSION 3.22)
project(purkinje_pendulum_hal VERSION 0.1.0 LANGUAGES CXX)

find_package(purkinje 0.1 REQUIRED)
include(GNUInstallDirs)

# A module a program dlopens (pendulum_hal_create / pendulum_hal_destroy); link the sources
# into your own program instead when it composes the loop itself.
add_library(pendulum_hal MODULE pendulum_hardware.cpp)
target_link_libraries(pendulum_hal PRIVATE purkinje::hal_api)
target_compile_options(pendulum_hal PRIVATE -Wall -Wextra -Wpedantic)
set_target_properties(pendulum_hal PROPERTIES PREFIX "libpurkinje_" CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
install(TARGETS pendulum_hal LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/purkinje/examples)
install(FILES pendulum_hardware.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pendulum_hal)
