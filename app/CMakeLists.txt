# The `purkinje` program: the one place that composes the loop, the arm, the plugins,
# the YAML configuration and the outputs. Its pieces form a library the tests link.
# Without the simulator (PURKINJE_BUILD_SIM=OFF, the aarch64 board) it runs robots over DDS:
# the Simbody files below are left out and PURKINJE_WITH_SIM is not defined.
if(NOT TARGET purkinje::hal_dds)
  message(STATUS "purkinje: the app needs the DDS backend (Cyclone DDS); not built")
  return()
endif()

find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Simbody QUIET)  # only for the version string in summary.json

add_library(purkinje_app STATIC
  src/yaml_reader.cpp
  src/arm_config_file.cpp
  src/identified_dynamics_file.cpp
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
  src/bench_dds.cpp
  src/bench_cerebellum.cpp
  src/controller_factory.cpp
  src/run_events.cpp
  src/ctl_command.cpp
  src/experiment_command.cpp
  src/experiment_plan.cpp
  src/experiment_runner.cpp
  src/experiment_report.cpp
  src/experiment_plots.cpp
  src/checkpoint.cpp
  src/checkpoint_resume.cpp
  src/soak_command.cpp
)
target_include_directories(purkinje_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(purkinje_app PUBLIC
  purkinje::rt_core purkinje::json purkinje::sim_config purkinje::hal_dds purkinje_cerebellum_bench yaml-cpp)
if(TARGET purkinje::sim_simbody)
  target_sources(purkinje_app PRIVATE src/in_process_arm_simbody.cpp src/sim_commands.cpp src/bench_loop.cpp src/sim_robot.cpp
    src/identify_dynamics_command.cpp)
  target_link_libraries(purkinje_app PUBLIC purkinje::sim_simbody purkinje::dynamics_validation)
  target_compile_definitions(purkinje_app PUBLIC PURKINJE_WITH_SIM)
else()
  target_sources(purkinje_app PRIVATE src/in_process_arm_none.cpp)
endif()
# The compiled-in config folder is the source tree's; a copied program finds
# <exe>/../share/purkinje/config instead (commands.cpp), where install puts it.
target_compile_definitions(purkinje_app PRIVATE
  PURKINJE_VERSION="${PROJECT_VERSION}"
  PURKINJE_YAML_CPP_VERSION="${yaml-cpp_VERSION}"
  PURKINJE_SIMBODY_VERSION="${Simbody_VERSION}"
  PURKINJE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
add_library(purkinje::app ALIAS purkinje_app)

add_executable(purkinje src/main.cpp)
target_link_libraries(purkinje PRIVATE purkinje_app CLI11::CLI11)
install(TARGETS purkinje RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/purkinje/config)
