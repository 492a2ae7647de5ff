# The config room: the strict YAML reader, the task and DDS files, the arm file's identified
# dynamics, the exit code of each error type.
add_executable(test_app_config test_yaml_reader.cpp test_task_config.cpp test_dds_config_file.cpp test_exit_code.cpp
  test_identified_dynamics_file.cpp)
target_link_libraries(test_app_config PRIVATE purkinje::app GTest::gtest_main)
target_compile_definitions(test_app_config PRIVATE PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_app_config TEST_PREFIX "app." DISCOVERY_TIMEOUT 30)
