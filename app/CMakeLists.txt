# The `purkinje` program: the one place that composes the loop, the arm, the plugins, the YAML
# configuration and the outputs. One static library per room, each linking only the rooms
# above it (config, trial, run, then experiment and tools, then arm); main.cpp is the command line.
# Without the simulator (PURKINJE_BUILD_SIM=OFF, the aarch64 board) it runs robots over DDS:
# the Simbody files below are left out and PURKINJE_WITH_SIM is not defined.
if(NOT TARGET purkinje::hal_dds)
  message(STATUS "purkinje: the app needs the DDS backend (Cyclone DDS); not built")
  return()
endif()

find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Simbody QUIET)  # only for the version string in summary.json

# config/: the YAML reader and the task, arm and DDS files; where the config folder is.
add_library(purkinje_app_config STATIC
  config/yaml_reader.cpp
  config/arm_config_file.cpp
  config/identified_dynamics_file.cpp
  config/task_config.cpp
  config/dds_config_file.cpp
  config/config_paths.cpp
  config/exit_code.cpp)
target_include_directories(purkinje_app_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(purkinje_app_config PUBLIC
  purkinje::types purkinje::plugin_api purkinje::sim_config purkinje::hal_dds yaml-cpp CLI11::CLI11)
# The compiled-in config folder is the source tree's; a copied program finds
# <exe>/../share/purkinje/config instead (config_paths.cpp), where install puts it.
target_compile_definitions(purkinje_app_config PRIVATE PURKINJE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
if(TARGET purkinje::sim_simbody)
  target_compile_definitions(purkinje_app_config PUBLIC PURKINJE_WITH_SIM)
endif()

# trial/: what a trial plays and how it is scored; the in-process arm it runs on.
add_library(purkinje_app_trial STATIC
  trial/trajectory.cpp
  trial/trial_order.cpp
  trial/trial_metrics.cpp)
target_link_libraries(purkinje_app_trial PUBLIC purkinje_app_config purkinje::loop)
if(TARGET purkinje::sim_simbody)
  target_sources(purkinje_app_trial PRIVATE trial/in_process_arm_simbody.cpp)
  target_link_libraries(purkinje_app_trial PUBLIC purkinje::sim_simbody)
else()
  target_sources(purkinje_app_trial PRIVATE trial/in_process_arm_none.cpp)
endif()

# run/: `purkinje run`, its checkpoints and its outputs.
add_library(purkinje_app_run STATIC
  run/run_options.cpp
  run/run_input.cpp
  run/run_hardware.cpp
  run/task_run.cpp
  run/run_trials.cpp
  run/run_wrap_up.cpp
  run/interrupt.cpp
  run/memory_watchdog.cpp
  run/run_task.cpp
  run/run_cli.cpp
  run/controller_factory.cpp
  run/run_events.cpp
  run/start_approach.cpp
  run/run_safety.cpp
  run/live_topics.cpp
  run/dds_run_record.cpp
  run/run_folder.cpp
  run/checkpoint.cpp
  run/checkpoint_resume.cpp
  run/trials_csv.cpp
  run/run_summary.cpp
  run/plots.cpp
  run/child_program.cpp
  run/progress.cpp)
target_link_libraries(purkinje_app_run PUBLIC purkinje_app_trial purkinje::rt_core purkinje::json purkinje::hal_dds)
target_compile_definitions(purkinje_app_run PRIVATE
  PURKINJE_VERSION="${PROJECT_VERSION}"
  PURKINJE_YAML_CPP_VERSION="${yaml-cpp_VERSION}"
  PURKINJE_SIMBODY_VERSION="${Simbody_VERSION}")

# experiment/: `purkinje experiment paper`.
add_library(purkinje_app_experiment STATIC
  experiment/experiment_command.cpp
  experiment/plan.cpp
  experiment/stage_builder.cpp
  experiment/task_path.cpp
  experiment/gain_rule.cpp
  experiment/runner.cpp
  experiment/report.cpp
  experiment/figures.cpp
  experiment/stiffness.cpp
  experiment/compliance_plan.cpp
  experiment/compliance_measure.cpp
  experiment/compliance_report.cpp

  experiment/stage_progress.cpp
  experiment/slurm_runner.cpp
  experiment/sweep_file.cpp
  experiment/stage_check.cpp
  experiment/sweep_plan.cpp
  experiment/sweep_report.cpp
  experiment/sweep_command.cpp)
target_link_libraries(purkinje_app_experiment PUBLIC purkinje_app_run)

# tools/: plugins, bench, soak, ctl, sim-robot, validate-dynamics, identify-dynamics.
add_library(purkinje_app_tools STATIC
  tools/tools_cli.cpp
  tools/commands.cpp
  tools/bench_dds.cpp
  tools/bench_cerebellum.cpp
  tools/cerebellum_bench.cpp
  tools/ctl.cpp
  tools/soak.cpp
  tools/process_memory.cpp)
target_link_libraries(purkinje_app_tools PUBLIC purkinje_app_run purkinje::cerebellum)
if(TARGET purkinje::sim_simbody)
  target_sources(purkinje_app_tools PRIVATE tools/sim_commands.cpp tools/bench_loop.cpp tools/sim_robot.cpp
    tools/sim_robot_state.cpp tools/identify_dynamics.cpp)
  target_link_libraries(purkinje_app_tools PUBLIC purkinje::dynamics_validation)
endif()

# arm/: `arm init` and `trajectory`, an arm file and its tasks from any URDF (the simulator's
# URDF reader and dynamics, so only with it).
if(TARGET purkinje::sim_simbody)
  add_library(purkinje_app_arm STATIC
    arm/arm_cli.cpp
    arm/arm_init.cpp
    arm/arm_file_text.cpp
    arm/actuator_rule.cpp
    arm/chain_kinematics.cpp
    arm/inverse_kinematics.cpp
    arm/cartesian_path.cpp
    arm/trajectory_command.cpp)
  target_link_libraries(purkinje_app_arm PUBLIC purkinje_app_experiment purkinje::sim_simbody)
endif()

# Every room, for the tests.
add_library(purkinje_app INTERFACE)
target_link_libraries(purkinje_app INTERFACE purkinje_app_experiment purkinje_app_tools)
if(TARGET purkinje_app_arm)
  target_link_libraries(purkinje_app INTERFACE purkinje_app_arm)
endif()
add_library(purkinje::app ALIAS purkinje_app)

add_executable(purkinje main.cpp)
target_link_libraries(purkinje PRIVATE purkinje_app)
install(TARGETS purkinje RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/purkinje/config)

# The cerebellum bench stand-alone (the board runs it from a copied tree): bench_cerebellum.
add_executable(bench_cerebellum tools/bench_cerebellum_main.cpp)
target_link_libraries(bench_cerebellum PRIVATE purkinje_app_tools)
