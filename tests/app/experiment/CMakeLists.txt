# The experiment room.
# `experiment paper --quick` (~40 s here): every stage a child process, and the report's tables
# checked against the stages' own trials.csv.
add_executable(test_app_experiment test_experiment_paper.cpp)
target_link_libraries(test_app_experiment PRIVATE GTest::gtest_main)
target_compile_definitions(test_app_experiment PRIVATE
  PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PURKINJE_PROGRAM="$<TARGET_FILE:purkinje>")
add_dependencies(test_app_experiment purkinje)
foreach(plugin cerebellar position hold)
  if(TARGET purkinje_controller_${plugin})
    add_dependencies(test_app_experiment purkinje_controller_${plugin})
  endif()
endforeach()
gtest_discover_tests(test_app_experiment TEST_PREFIX "app." DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 600)

# The stiffness estimator against analytic plants (a link under a PD, with a series spring, a
# 2-link arm, a driven mass-spring-damper); well under a second.
add_executable(test_app_stiffness test_stiffness.cpp)
target_link_libraries(test_app_stiffness PRIVATE purkinje::app GTest::gtest_main)
gtest_discover_tests(test_app_stiffness TEST_PREFIX "app." DISCOVERY_TIMEOUT 30)

# `experiment compliance --quick` (~100 s here, loaded): its tables against the stages' own CSV files.
add_executable(test_app_experiment_compliance test_experiment_compliance.cpp)
target_link_libraries(test_app_experiment_compliance PRIVATE GTest::gtest_main)
target_compile_definitions(test_app_experiment_compliance PRIVATE
  PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PURKINJE_PROGRAM="$<TARGET_FILE:purkinje>")
add_dependencies(test_app_experiment_compliance purkinje)
foreach(plugin cerebellar position factory hold)
  if(TARGET purkinje_controller_${plugin})
    add_dependencies(test_app_experiment_compliance purkinje_controller_${plugin})
  endif()
endforeach()
gtest_discover_tests(test_app_experiment_compliance TEST_PREFIX "app." DISCOVERY_TIMEOUT 30
  PROPERTIES TIMEOUT 600 LABELS slow)
