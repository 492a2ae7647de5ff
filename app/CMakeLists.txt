# The `purkinje` program: the one place that composes the loop, the arm, the plugins,
# the YAML configuration and the outputs. Its pieces form a library the tests link.
if(NOT TARGET purkinje::sim_simbody)
  message(STATUS "purkinje: the app needs the Simbody arm (PURKINJE_BUILD_SIM=ON); not built")
  return()
endif()

find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Simbody QUIET)  # only for the version string in summary.json

add_library(purkinje_app STATIC
  src/yaml_reader.cpp
  src/arm_config_file.cpp
  src/task_config.cpp
  src/trajectory.cpp
  src/trial_order.cpp
  src/trial_metrics.cpp
  src/trials_csv.cpp
  src/run_summary.cpp
  src/plots.cpp
  src/progress.cpp
  src/run_command.cpp
  src/commands.cpp
  src/dds_config_file.cpp
  src/start_approach.cpp
  src/sim_robot.cpp
  src/bench_dds.cpp
  src/bench_cerebellum.cpp
  src/controller_factory.cpp
  src/run_events.cpp
  src/ctl_command.cpp
)
target_include_directories(purkinje_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(purkinje_app PUBLIC
  purkinje::rt_core purkinje::json purkinje::sim_simbody purkinje::dynamics_validation purkinje::hal_dds
  purkinje_cerebellum_bench yaml-cpp)
target_compile_definitions(purkinje_app PRIVATE
  PURKINJE_VERSION="${PROJECT_VERSION}"
  PURKINJE_YAML_CPP_VERSION="${yaml-cpp_VERSION}"
  PURKINJE_SIMBODY_VERSION="${Simbody_VERSION}"
  PURKINJE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
add_library(purkinje::app ALIAS purkinje_app)

add_executable(purkinje src/main.cpp)
target_link_libraries(purkinje PRIVATE purkinje_app CLI11::CLI11)
install(TARGETS purkinje RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
