# Needs the Simbody arm (PURKINJE_BUILD_SIM); absent, there is nothing to validate.
if(NOT TARGET purkinje::dynamics_validation)
  return()
endif()

add_executable(sim_validation_tests
  acceleration_estimate_test.cpp
  dynamics_recording_test.cpp
  dynamics_validation_test.cpp
  dynamics_identification_test.cpp
  constrained_least_squares_test.cpp
)
target_link_libraries(sim_validation_tests PRIVATE purkinje::dynamics_validation GTest::gmock GTest::gtest_main)
target_compile_definitions(sim_validation_tests PRIVATE
  PURKINJE_BAXTER_URDF="${PROJECT_SOURCE_DIR}/config/baxter/baxter.urdf")
gtest_discover_tests(sim_validation_tests TEST_PREFIX "sim_validation.")
