# Checks the arm model's inverse dynamics against torques recorded on a real arm
# (docs/dynamics-validation.md). Offline tooling: allocates freely, never on the RT path.
add_library(purkinje_dynamics_validation STATIC
  src/dynamics_recording.cpp
  src/acceleration_estimate.cpp
  src/dynamics_validation.cpp
  src/report_format.cpp
)
target_include_directories(purkinje_dynamics_validation PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(purkinje_dynamics_validation PUBLIC purkinje::sim_simbody PRIVATE purkinje::json)
add_library(purkinje::dynamics_validation ALIAS purkinje_dynamics_validation)
