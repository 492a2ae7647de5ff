# The run room: `purkinje run` in-process and as a user runs it, checkpoints, swaps, DDS.
# A run's steps in-process on the mock HAL, with the hold and position plugins.
add_executable(test_app_run_steps test_run_steps.cpp)
target_link_libraries(test_app_run_steps PRIVATE purkinje::app purkinje::hal_mock GTest::gtest_main)
target_compile_definitions(test_app_run_steps PRIVATE PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_app_run_steps purkinje_controller_hold purkinje_controller_position)
gtest_discover_tests(test_app_run_steps TEST_PREFIX "app." DISCOVERY_TIMEOUT 30)

# gnuplot and the other programs a command starts, without a shell; a folder of any name.
add_executable(test_app_child_program test_child_program.cpp)
target_link_libraries(test_app_child_program PRIVATE purkinje::app GTest::gtest_main)
target_compile_definitions(test_app_child_program PRIVATE
  PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PURKINJE_PROGRAM="$<TARGET_FILE:purkinje>")
add_dependencies(test_app_child_program purkinje purkinje_controller_position)
gtest_discover_tests(test_app_child_program TEST_PREFIX "app." DISCOVERY_TIMEOUT 30)

# The factory plugin's model of Baxter's position mode against the paper's three figures.
add_executable(test_app_factory_baseline test_factory_baseline.cpp)
target_link_libraries(test_app_factory_baseline PRIVATE purkinje::app GTest::gtest_main)
target_compile_definitions(test_app_factory_baseline PRIVATE
  PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PURKINJE_TEST_PLUGIN_DIR="${PURKINJE_PLUGIN_OUTPUT_DIR}")
add_dependencies(test_app_factory_baseline purkinje_controller_factory)
gtest_discover_tests(test_app_factory_baseline TEST_PREFIX "app." DISCOVERY_TIMEOUT 30)

# Runs the built program (and the hold/position plugins it loads) in a temp folder.
add_executable(test_app_program test_run_command.cpp)
target_link_libraries(test_app_program PRIVATE GTest::gtest_main)
target_compile_definitions(test_app_program PRIVATE
  PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PURKINJE_PROGRAM="$<TARGET_FILE:purkinje>")
add_dependencies(test_app_program purkinje)
foreach(plugin hold position)
  if(TARGET purkinje_controller_${plugin})
    add_dependencies(test_app_program purkinje_controller_${plugin})
  endif()
endforeach()
gtest_discover_tests(test_app_program TEST_PREFIX "app." DISCOVERY_TIMEOUT 30)

# Closed-loop learning on the simulated arm: minutes, not seconds, so labelled slow (left out
# of the asan run; the release run keeps it).
set(PURKINJE_LEARNING_TRIALS 100 CACHE STRING "Trials of the closed-loop learning test")
add_executable(test_app_learning test_learning.cpp)
target_link_libraries(test_app_learning PRIVATE GTest::gtest_main)
target_compile_definitions(test_app_learning PRIVATE
  PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PURKINJE_PROGRAM="$<TARGET_FILE:purkinje>"
  PURKINJE_LEARNING_TRIALS=${PURKINJE_LEARNING_TRIALS})
add_dependencies(test_app_learning purkinje purkinje_controller_factory)
if(TARGET purkinje_controller_cerebellar)
  add_dependencies(test_app_learning purkinje_controller_cerebellar)
endif()
gtest_discover_tests(test_app_learning TEST_PREFIX "app." DISCOVERY_TIMEOUT 30
  PROPERTIES LABELS slow TIMEOUT 900)

# Checkpoints and --resume: runs killed with SIGKILL / SIGTERM, a reduced network, seconds each.
add_executable(test_app_resume test_resume.cpp)
target_link_libraries(test_app_resume PRIVATE GTest::gtest_main)
target_compile_definitions(test_app_resume PRIVATE
  PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PURKINJE_PROGRAM="$<TARGET_FILE:purkinje>")
add_dependencies(test_app_resume purkinje)
if(TARGET purkinje_controller_cerebellar)
  add_dependencies(test_app_resume purkinje_controller_cerebellar)
endif()
gtest_discover_tests(test_app_resume TEST_PREFIX "app." DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)

# A plugin that outputs NaN after 100 updates, kept out of the real plugin directory.
set(app_test_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/test_plugins)
add_library(purkinje_test_plugin_nan_torque MODULE nan_torque_plugin.cpp)
target_link_libraries(purkinje_test_plugin_nan_torque PRIVATE purkinje::plugin_api)
set_target_properties(purkinje_test_plugin_nan_torque PROPERTIES
  OUTPUT_NAME nan_torque PREFIX "libpurkinje_" LIBRARY_OUTPUT_DIRECTORY ${app_test_plugin_dir}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# One that allocates 1 MiB per update (up to 512 MiB): the memory watchdog's test.
add_library(purkinje_test_plugin_leaky MODULE leaky_plugin.cpp)
target_link_libraries(purkinje_test_plugin_leaky PRIVATE purkinje::plugin_api)
set_target_properties(purkinje_test_plugin_leaky PROPERTIES
  OUTPUT_NAME leaky PREFIX "libpurkinje_" LIBRARY_OUTPUT_DIRECTORY ${app_test_plugin_dir}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(test_app_run_steps PRIVATE PURKINJE_TEST_APP_PLUGIN_DIR="${app_test_plugin_dir}")
add_dependencies(test_app_run_steps purkinje_test_plugin_leaky)

# `sim-robot` and `run --hal dds` as two processes over Cyclone on loopback, and the DDS
# side's pieces. Each test has its own domain id; Cyclone is bound to lo.
add_executable(test_app_dds test_run_over_dds.cpp)
target_link_libraries(test_app_dds PRIVATE purkinje::app GTest::gtest_main)
target_compile_definitions(test_app_dds PRIVATE
  PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PURKINJE_PROGRAM="$<TARGET_FILE:purkinje>"
  PURKINJE_TEST_APP_PLUGIN_DIR="${app_test_plugin_dir}")
add_dependencies(test_app_dds purkinje purkinje_test_plugin_nan_torque)

if(TARGET purkinje_controller_position)
  add_dependencies(test_app_dds purkinje_controller_position)
endif()
gtest_discover_tests(test_app_dds TEST_PREFIX "app." DISCOVERY_TIMEOUT 30 PROPERTIES
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/dds/cyclonedds-loopback.xml" TIMEOUT 240)

# The live-plot topics' RT side allocates nothing. Own executable: the allocation guard.
add_executable(test_app_live test_live_topics.cpp)
target_link_libraries(test_app_live PRIVATE purkinje::app purkinje_test_alloc_guard GTest::gtest_main)
gtest_discover_tests(test_app_live TEST_PREFIX "app." DISCOVERY_TIMEOUT 30 PROPERTIES
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/dds/cyclonedds-loopback.xml")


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

# The --out folder: its lock, an earlier run's outputs, who may write it, a dead run's socket.
add_executable(test_app_run_folder test_run_folder.cpp)
target_link_libraries(test_app_run_folder PRIVATE purkinje::app purkinje::hal_mock GTest::gtest_main)
target_compile_definitions(test_app_run_folder PRIVATE PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_app_run_folder purkinje_controller_hold)
gtest_discover_tests(test_app_run_folder TEST_PREFIX "app." DISCOVERY_TIMEOUT 30)
