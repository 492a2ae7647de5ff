# Needs the Simbody arm (PURKINJE_BUILD_SIM); absent, there is nothing to validate.
if(NOT TARGET purkinje::dynamics_validation)
  return()
endif()

add_executable(sim_validation_tests
  test_acceleration_estimate.cpp
  test_dynamics_recording.cpp
  test_dynamics_validation.cpp
  test_dynamics_identification.cpp
  test_constrained_least_squares.cpp
)
target_link_libraries(sim_validation_tests PRIVATE purkinje::dynamics_validation GTest::gmock GTest::gtest_main)
target_compile_definitions(sim_validation_tests PRIVATE
  PURKINJE_BAXTER_URDF="${PROJECT_SOURCE_DIR}/config/baxter/baxter.urdf")
gtest_discover_tests(sim_validation_tests TEST_PREFIX "sim_validation.")
