# The tools room.
# `bench cerebellum` and `bench loop` --json (0.2 s each, full network): the keys app/README.md lists.
add_executable(test_app_bench_program test_bench.cpp)
target_link_libraries(test_app_bench_program PRIVATE GTest::gtest_main)
target_compile_definitions(test_app_bench_program PRIVATE
  PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PURKINJE_PROGRAM="$<TARGET_FILE:purkinje>")
add_dependencies(test_app_bench_program purkinje)
if(TARGET purkinje_controller_cerebellar)
  add_dependencies(test_app_bench_program purkinje_controller_cerebellar)
endif()
gtest_discover_tests(test_app_bench_program TEST_PREFIX "app." DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)

# `sim-robot`: its commands and its state, and its gravity compensation as a child process over
# Cyclone on loopback (each test its own domain).
add_executable(test_app_sim_robot test_sim_robot.cpp test_sim_robot_state.cpp)
target_link_libraries(test_app_sim_robot PRIVATE purkinje::app GTest::gtest_main)
target_compile_definitions(test_app_sim_robot PRIVATE
  PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PURKINJE_PROGRAM="$<TARGET_FILE:purkinje>")
add_dependencies(test_app_sim_robot purkinje)
gtest_discover_tests(test_app_sim_robot TEST_PREFIX "app." DISCOVERY_TIMEOUT 30 PROPERTIES
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/dds/cyclonedds-loopback.xml" TIMEOUT 240)

# `identify-dynamics` as a user runs it, on a pendulum whose torque is closed form (seconds).
add_executable(test_app_identify_dynamics test_identify_dynamics.cpp)
target_link_libraries(test_app_identify_dynamics PRIVATE GTest::gtest_main)
target_compile_definitions(test_app_identify_dynamics PRIVATE
  PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PURKINJE_PROGRAM="$<TARGET_FILE:purkinje>")
add_dependencies(test_app_identify_dynamics purkinje)
gtest_discover_tests(test_app_identify_dynamics TEST_PREFIX "app." DISCOVERY_TIMEOUT 30)

# `ctl` against forked servers that spoof a run's socket: refused unless the run's own.
add_executable(test_app_ctl test_ctl.cpp)
target_link_libraries(test_app_ctl PRIVATE purkinje::app GTest::gtest_main)
gtest_discover_tests(test_app_ctl TEST_PREFIX "app." DISCOVERY_TIMEOUT 30)
