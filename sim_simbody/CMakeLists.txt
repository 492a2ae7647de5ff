# The arm's configuration types (no Simbody): always built, the app reads them without the sim.
add_library(purkinje_sim_config STATIC src/arm_config.cpp)
target_include_directories(purkinje_sim_config
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(purkinje_sim_config PUBLIC purkinje::types)
add_library(purkinje::sim_config ALIAS purkinje_sim_config)
if(NOT PURKINJE_BUILD_SIM)
  return()
endif()

# The Simbody arm: a HAL backend (SimbodyArm) and off-RT rigid-body services (ArmModel).
find_package(Simbody REQUIRED)
find_package(urdfdom REQUIRED)

add_library(purkinje_sim_simbody STATIC
  src/urdf_chain.cpp
  src/simbody_chain.cpp
  src/arm_model.cpp
  src/dynamics_regressor.cpp
  src/identified_chain.cpp
  src/sea_force.cpp
  src/sea_w_matrix.cpp
  src/arm_integrator.cpp
  src/ros2_integrator.cpp
  src/simbody_arm.cpp
  src/sim_bench.cpp
)
target_include_directories(purkinje_sim_simbody
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(purkinje_sim_simbody
  PUBLIC purkinje::hal_api purkinje::sim_config
  PRIVATE SimTKsimbody urdfdom::urdfdom_model)
# Simbody 3.7's ID types give "ambiguous operator==" under C++20's reversed comparisons:
# what includes Simbody builds as C++17 (the public headers are plain and pimpl'd).
set_target_properties(purkinje_sim_simbody PROPERTIES CXX_STANDARD 17)
# g++ 12 -O2 false positives inside Simbody's Vec.h.
target_compile_options(purkinje_sim_simbody PRIVATE -Wno-array-bounds)
# Debian builds libSimTKcommon without NDEBUG, and its inline State code lays out cache
# entries by NDEBUG: our copies must match the library's, or one overrides the other and
# the State is read with the wrong layout (a crash in realizeTopology).
target_compile_options(purkinje_sim_simbody PRIVATE -UNDEBUG)
add_library(purkinje::sim_simbody ALIAS purkinje_sim_simbody)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/validation/CMakeLists.txt)
  add_subdirectory(validation)
endif()
