# Checks the arm model's inverse dynamics against torques recorded on a real arm, and
# identifies the arm's dynamics from them (docs/dynamics-validation.md). Offline tooling:
# allocates freely, never on the RT path.
find_package(Eigen3 REQUIRED)
add_library(purkinje_dynamics_validation STATIC
  src/dynamics_recording.cpp
  src/acceleration_estimate.cpp
  src/dynamics_validation.cpp
  src/report_format.cpp
  src/pseudo_inertia.cpp
  src/constrained_least_squares.cpp
  src/identification_normal_equations.cpp
  src/dynamics_identification.cpp
  src/identification_report.cpp
)
target_include_directories(purkinje_dynamics_validation PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(purkinje_dynamics_validation PUBLIC purkinje::sim_simbody Eigen3::Eigen PRIVATE purkinje::json)
add_library(purkinje::dynamics_validation ALIAS purkinje_dynamics_validation)
