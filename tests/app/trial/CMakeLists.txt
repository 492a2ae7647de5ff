# The trial room: the trajectory files, the loop's torque hold, the paper's MAE and the loop's reference source.
add_executable(test_app_trial test_trajectory.cpp test_gravity_hold.cpp)
target_link_libraries(test_app_trial PRIVATE purkinje::app purkinje_test_alloc_guard GTest::gtest_main)
target_compile_definitions(test_app_trial PRIVATE PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_app_trial TEST_PREFIX "app." DISCOVERY_TIMEOUT 30)

add_executable(test_app_metrics test_trial_metrics.cpp test_trial_reference.cpp)
target_link_libraries(test_app_metrics PRIVATE purkinje::app purkinje_test_alloc_guard GTest::gtest_main)
gtest_discover_tests(test_app_metrics TEST_PREFIX "app." DISCOVERY_TIMEOUT 30)
