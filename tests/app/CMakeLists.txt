# The app's pieces (configuration, trajectories, metrics) and the program as a user runs it.
if(NOT TARGET purkinje::app)
  return()
endif()

# The program as the board runs it (the aarch64 preset: under qemu, no simulator): it starts,
# and it finds the three plugins the build made.
if(NOT TARGET purkinje::sim_simbody)
  add_test(NAME app.program_help COMMAND purkinje --help)
  set_tests_properties(app.program_help PROPERTIES PASS_REGULAR_EXPRESSION "run;plugins")
  add_test(NAME app.program_plugins COMMAND purkinje plugins)
  set_tests_properties(app.program_plugins PROPERTIES
    PASS_REGULAR_EXPRESSION "cerebellar +abi [0-9]+.*hold +abi [0-9]+.*position +abi [0-9]+"
    FAIL_REGULAR_EXPRESSION "FAILED")
  add_test(NAME app.program_no_simulator COMMAND purkinje run ${PROJECT_SOURCE_DIR}/config/tasks/circle.yaml --hal sim)
  set_tests_properties(app.program_no_simulator PROPERTIES PASS_REGULAR_EXPRESSION "this build has no simulator")
  return()
endif()

add_executable(test_app_config test_yaml_reader.cpp test_task_config.cpp test_trajectory.cpp
  test_identified_dynamics_file.cpp)
target_link_libraries(test_app_config PRIVATE purkinje::app GTest::gtest_main)
target_compile_definitions(test_app_config PRIVATE PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_app_config TEST_PREFIX "app." DISCOVERY_TIMEOUT 30)

add_executable(test_app_metrics test_trial_metrics.cpp test_trial_reference.cpp)
target_link_libraries(test_app_metrics PRIVATE purkinje::app purkinje_test_alloc_guard GTest::gtest_main)
gtest_discover_tests(test_app_metrics TEST_PREFIX "app." DISCOVERY_TIMEOUT 30)

# The factory plugin's model of Baxter's position mode against the paper's three figures.
add_executable(test_app_factory_baseline test_factory_baseline.cpp)
target_link_libraries(test_app_factory_baseline PRIVATE purkinje::app GTest::gtest_main)
target_compile_definitions(test_app_factory_baseline PRIVATE
  PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PURKINJE_TEST_PLUGIN_DIR="${PURKINJE_PLUGIN_OUTPUT_DIR}")
add_dependencies(test_app_factory_baseline purkinje_controller_factory)
gtest_discover_tests(test_app_factory_baseline TEST_PREFIX "app." DISCOVERY_TIMEOUT 30)

# Runs the built program (and the hold/position plugins it loads) in a temp folder.
add_executable(test_app_program test_program.cpp test_identify_dynamics_program.cpp)
target_link_libraries(test_app_program PRIVATE GTest::gtest_main)
target_include_directories(test_app_program PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_app_program PRIVATE
  PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PURKINJE_PROGRAM="$<TARGET_FILE:purkinje>")
add_dependencies(test_app_program purkinje)
foreach(plugin hold position)
  if(TARGET purkinje_controller_${plugin})
    add_dependencies(test_app_program purkinje_controller_${plugin})
  endif()
endforeach()
gtest_discover_tests(test_app_program TEST_PREFIX "app." DISCOVERY_TIMEOUT 30)

# `bench cerebellum` and `bench loop` --json (0.2 s each, full network): issue 6's keys.
add_executable(test_app_bench_program test_bench_program.cpp)
target_link_libraries(test_app_bench_program PRIVATE GTest::gtest_main)
target_include_directories(test_app_bench_program PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_app_bench_program PRIVATE
  PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PURKINJE_PROGRAM="$<TARGET_FILE:purkinje>")
add_dependencies(test_app_bench_program purkinje)
if(TARGET purkinje_controller_cerebellar)
  add_dependencies(test_app_bench_program purkinje_controller_cerebellar)
endif()
gtest_discover_tests(test_app_bench_program TEST_PREFIX "app." DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)

# Closed-loop learning on the simulated arm: minutes, not seconds, so labelled slow (left out
# of the asan run; the release run keeps it). 200 trials: on the identified Baxter arm the
# cerebellum's 10-trial window passes the factory control from trial 121 (trials.csv of
# `run config/tasks/circle.yaml`), 80 on the URDF arm; by 200 it is 28 % below it.
set(PURKINJE_LEARNING_TRIALS 200 CACHE STRING "Trials of the closed-loop learning test")
add_executable(test_app_learning test_learning.cpp)
target_link_libraries(test_app_learning PRIVATE GTest::gtest_main)
target_include_directories(test_app_learning PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_app_learning PRIVATE
  PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PURKINJE_PROGRAM="$<TARGET_FILE:purkinje>"
  PURKINJE_LEARNING_TRIALS=${PURKINJE_LEARNING_TRIALS})
add_dependencies(test_app_learning purkinje purkinje_controller_factory)
if(TARGET purkinje_controller_cerebellar)
  add_dependencies(test_app_learning purkinje_controller_cerebellar)
endif()
gtest_discover_tests(test_app_learning TEST_PREFIX "app." DISCOVERY_TIMEOUT 30
  PROPERTIES LABELS slow TIMEOUT 1800)

# Checkpoints and --resume: runs killed with SIGKILL / SIGTERM, a reduced network, seconds each.
add_executable(test_app_resume test_resume.cpp)
target_link_libraries(test_app_resume PRIVATE GTest::gtest_main)
target_include_directories(test_app_resume PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_app_resume PRIVATE
  PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PURKINJE_PROGRAM="$<TARGET_FILE:purkinje>")
add_dependencies(test_app_resume purkinje)
if(TARGET purkinje_controller_cerebellar)
  add_dependencies(test_app_resume purkinje_controller_cerebellar)
endif()
gtest_discover_tests(test_app_resume TEST_PREFIX "app." DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)

# `sim-robot` and `run --hal dds` as two processes over Cyclone on loopback, and the DDS
# side's pieces. Each test has its own domain id; Cyclone is bound to lo.
add_executable(test_app_dds test_dds_program.cpp)
target_link_libraries(test_app_dds PRIVATE purkinje::app GTest::gtest_main)
target_include_directories(test_app_dds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_app_dds PRIVATE
  PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PURKINJE_PROGRAM="$<TARGET_FILE:purkinje>")
add_dependencies(test_app_dds purkinje)
if(TARGET purkinje_controller_position)
  add_dependencies(test_app_dds purkinje_controller_position)
endif()
gtest_discover_tests(test_app_dds TEST_PREFIX "app." DISCOVERY_TIMEOUT 30 PROPERTIES
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/dds/cyclonedds-loopback.xml" TIMEOUT 240)

# A plugin that outputs NaN after 100 updates, kept out of the real plugin directory.
set(app_test_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/test_plugins)
add_library(purkinje_test_plugin_nan_torque MODULE nan_torque_plugin.cpp)
target_link_libraries(purkinje_test_plugin_nan_torque PRIVATE purkinje::plugin_api)
set_target_properties(purkinje_test_plugin_nan_torque PROPERTIES
  OUTPUT_NAME nan_torque PREFIX "libpurkinje_" LIBRARY_OUTPUT_DIRECTORY ${app_test_plugin_dir}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# 100 swaps in-process with the full cerebellum (mock HAL: zero allocations) and on the
# Simbody arm (the torque-step bound). Own executable: the allocation guard replaces new/delete.
add_executable(test_app_swap test_swap_run.cpp)
target_link_libraries(test_app_swap PRIVATE purkinje::app purkinje::hal_mock purkinje_test_alloc_guard GTest::gtest_main)
target_compile_definitions(test_app_swap PRIVATE PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_app_swap purkinje_controller_cerebellar purkinje_controller_hold purkinje_controller_position)
gtest_discover_tests(test_app_swap TEST_PREFIX "app." DISCOVERY_TIMEOUT 30)

# `purkinje ctl` against a running `purkinje run`, broken plugins loaded while it runs, a NaN
# plugin's fall-back, and the cerebellum's error after a swap away and back.
add_executable(test_app_swap_program test_swap_program.cpp)
target_link_libraries(test_app_swap_program PRIVATE GTest::gtest_main)
target_include_directories(test_app_swap_program PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_app_swap_program PRIVATE
  PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PURKINJE_PROGRAM="$<TARGET_FILE:purkinje>"
  PURKINJE_TEST_BAD_PLUGIN_DIR="${PROJECT_BINARY_DIR}/tests/rt_core/bad_plugins"
  PURKINJE_TEST_APP_PLUGIN_DIR="${app_test_plugin_dir}")
add_dependencies(test_app_swap_program purkinje purkinje_test_plugin_nan_torque
  purkinje_test_plugin_throwing purkinje_test_plugin_bad_abi)
foreach(plugin hold position cerebellar)
  if(TARGET purkinje_controller_${plugin})
    add_dependencies(test_app_swap_program purkinje_controller_${plugin})
  endif()
endforeach()
gtest_discover_tests(test_app_swap_program TEST_PREFIX "app." DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)

# 41 trials of the circle with the full cerebellum (~20 s in release): labelled slow.
add_executable(test_app_swap_learning test_swap_learning.cpp)
target_link_libraries(test_app_swap_learning PRIVATE GTest::gtest_main)
target_include_directories(test_app_swap_learning PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_app_swap_learning PRIVATE
  PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PURKINJE_PROGRAM="$<TARGET_FILE:purkinje>")
add_dependencies(test_app_swap_learning purkinje)
foreach(plugin cerebellar position hold)
  if(TARGET purkinje_controller_${plugin})
    add_dependencies(test_app_swap_learning purkinje_controller_${plugin})
  endif()
endforeach()
gtest_discover_tests(test_app_swap_learning TEST_PREFIX "app." DISCOVERY_TIMEOUT 30
  PROPERTIES LABELS slow TIMEOUT 600)

# `experiment paper --quick` (~40 s here): every stage a child process, and the report's tables
# checked against the stages' own trials.csv.
add_executable(test_app_experiment test_experiment.cpp)
target_link_libraries(test_app_experiment PRIVATE GTest::gtest_main)
target_include_directories(test_app_experiment PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_app_experiment PRIVATE
  PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PURKINJE_PROGRAM="$<TARGET_FILE:purkinje>")
add_dependencies(test_app_experiment purkinje)
foreach(plugin cerebellar position hold)
  if(TARGET purkinje_controller_${plugin})
    add_dependencies(test_app_experiment purkinje_controller_${plugin})
  endif()
endforeach()
gtest_discover_tests(test_app_experiment TEST_PREFIX "app." DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 600)
