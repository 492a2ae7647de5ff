# The arm room: `arm init` on Baxter's URDF and tiny planar ones, its file under a position run;
# the kinematics and IK against closed forms; `trajectory` against the authors' circle and eight;
# a second arm (hexa6) from its URDF to position and cerebellar runs.
if(NOT TARGET purkinje_app_arm)
  return()
endif()
add_executable(test_app_arm test_arm_init.cpp test_inverse_kinematics.cpp test_second_arm.cpp)
target_link_libraries(test_app_arm PRIVATE purkinje::app GTest::gtest_main)
target_compile_definitions(test_app_arm PRIVATE PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_app_arm purkinje_controller_position purkinje_controller_hold purkinje_controller_cerebellar)
gtest_discover_tests(test_app_arm TEST_PREFIX "app." DISCOVERY_TIMEOUT 30)
