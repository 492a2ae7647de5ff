# The Simbody arm's tests: physics with analytic answers (pendulum), URDF parsing and its
# errors, the series elastic actuators, POSITION control and lockstep time.
set(PURKINJE_SIM_TEST_DEFS PURKINJE_BAXTER_URDF="${PROJECT_SOURCE_DIR}/config/baxter/baxter.urdf")

add_executable(purkinje_sim_model_tests test_urdf_chain.cpp test_arm_model.cpp test_dynamics_regressor.cpp)
target_link_libraries(purkinje_sim_model_tests PRIVATE purkinje::sim_simbody GTest::gtest_main)
target_compile_definitions(purkinje_sim_model_tests PRIVATE ${PURKINJE_SIM_TEST_DEFS})
gtest_discover_tests(purkinje_sim_model_tests TEST_PREFIX "sim." DISCOVERY_TIMEOUT 60)

add_executable(purkinje_sim_arm_tests test_pendulum.cpp test_sea.cpp test_position_control.cpp
  test_lockstep.cpp test_perturbation.cpp test_ros2_integrator.cpp test_sea_w_matrix.cpp
  test_integration_accuracy.cpp test_joint_friction.cpp)
target_include_directories(purkinje_sim_arm_tests PRIVATE ${PROJECT_SOURCE_DIR}/sim_simbody/src)
target_link_libraries(purkinje_sim_arm_tests PRIVATE purkinje::sim_simbody purkinje_test_alloc_guard
  GTest::gtest_main)
target_compile_definitions(purkinje_sim_arm_tests PRIVATE ${PURKINJE_SIM_TEST_DEFS})
gtest_discover_tests(purkinje_sim_arm_tests TEST_PREFIX "sim." DISCOVERY_TIMEOUT 60)
