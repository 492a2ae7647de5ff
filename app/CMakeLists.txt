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
  config/yaml_reader.cpp
  config/arm_config_file.cpp
  config/task_config.cpp
  trial/trajectory.cpp
  trial/trial_order.cpp
  trial/trial_metrics.cpp
  run/trials_csv.cpp
  run/run_summary.cpp
  run/plots.cpp
  run/progress.cpp
  run/run_task.cpp
  tools/commands.cpp
  config/dds_config_file.cpp
  run/start_approach.cpp
  tools/bench_dds.cpp
  tools/bench_cerebellum.cpp
  tools/cerebellum_bench.cpp
  run/controller_factory.cpp
  run/run_events.cpp
  tools/ctl.cpp
  experiment/experiment_command.cpp
  experiment/plan.cpp
  experiment/runner.cpp
  experiment/report.cpp
  experiment/figures.cpp
  run/checkpoint.cpp
  run/checkpoint_resume.cpp
  tools/soak.cpp
)
target_include_directories(purkinje_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(purkinje_app PUBLIC
  purkinje::rt_core purkinje::json purkinje::sim_config purkinje::hal_dds purkinje::cerebellum yaml-cpp)
if(TARGET purkinje::sim_simbody)
  target_sources(purkinje_app PRIVATE trial/in_process_arm_simbody.cpp tools/sim_commands.cpp tools/bench_loop.cpp tools/sim_robot.cpp)
  target_link_libraries(purkinje_app PUBLIC purkinje::sim_simbody purkinje::dynamics_validation)
  target_compile_definitions(purkinje_app PUBLIC PURKINJE_WITH_SIM)
else()
  target_sources(purkinje_app PRIVATE trial/in_process_arm_none.cpp)
endif()
# The compiled-in config folder is the source tree's; a copied program finds
# <exe>/../share/purkinje/config instead (config paths), where install puts it.
target_compile_definitions(purkinje_app PRIVATE
  PURKINJE_VERSION="${PROJECT_VERSION}"
  PURKINJE_YAML_CPP_VERSION="${yaml-cpp_VERSION}"
  PURKINJE_SIMBODY_VERSION="${Simbody_VERSION}"
  PURKINJE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
add_library(purkinje::app ALIAS purkinje_app)
# `purkinje bench cerebellum` reads the circle task's trajectory from the source tree.
set_source_files_properties(tools/cerebellum_bench.cpp PROPERTIES
  COMPILE_DEFINITIONS PURKINJE_TRAJECTORY_DIR="${PROJECT_SOURCE_DIR}/config/trajectories")
# The same bench stand-alone (the board runs it from a copied tree): bench_cerebellum.
add_executable(bench_cerebellum tools/bench_cerebellum_main.cpp)
target_link_libraries(bench_cerebellum PRIVATE purkinje_app)

add_executable(purkinje main.cpp)
target_link_libraries(purkinje PRIVATE purkinje_app CLI11::CLI11)
install(TARGETS purkinje RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/purkinje/config)
