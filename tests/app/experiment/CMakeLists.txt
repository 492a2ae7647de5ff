# The experiment room.
# `experiment paper --quick` with its compliance group (60-120 s here at load 7-12): every stage a
# child process, and the report's tables checked against the stages' own trials.csv and forces.csv.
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

# `experiment sweep`: the sweep file and its plan in process; the command end to end (~10 s).
add_executable(test_app_sweep test_sweep_file.cpp)
target_link_libraries(test_app_sweep PRIVATE purkinje::app GTest::gtest_main)
target_compile_definitions(test_app_sweep PRIVATE PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The plan configures each point's controller: the plugins must be built.
foreach(plugin position cerebellar)
  if(TARGET purkinje_controller_${plugin})
    add_dependencies(test_app_sweep purkinje_controller_${plugin})
  endif()
endforeach()
gtest_discover_tests(test_app_sweep TEST_PREFIX "app." DISCOVERY_TIMEOUT 30)

foreach(t sweep_program sweep_slurm)
  add_executable(test_app_${t} test_${t}.cpp)
  target_link_libraries(test_app_${t} PRIVATE GTest::gtest_main)
  target_compile_definitions(test_app_${t} PRIVATE
    PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PURKINJE_PROGRAM="$<TARGET_FILE:purkinje>"
    PURKINJE_TEST_APP_PLUGIN_DIR="$<TARGET_FILE_DIR:purkinje_test_plugin_leaky>")
  add_dependencies(test_app_${t} purkinje purkinje_controller_position purkinje_test_plugin_leaky)
endforeach()
gtest_discover_tests(test_app_sweep_program TEST_PREFIX "app." DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)

# The same sweep on a real one-node Slurm (tests/slurm/cluster.sh), started and stopped around
# the tests; they skip, saying why, on a machine without Slurm.
set(slurm_cluster ${CMAKE_CURRENT_BINARY_DIR}/slurm-cluster)
add_test(NAME app.slurm_cluster_start COMMAND ${PROJECT_SOURCE_DIR}/tests/slurm/cluster.sh start ${slurm_cluster})
add_test(NAME app.slurm_cluster_stop COMMAND ${PROJECT_SOURCE_DIR}/tests/slurm/cluster.sh stop ${slurm_cluster})
set_tests_properties(app.slurm_cluster_start PROPERTIES FIXTURES_SETUP slurm_cluster LABELS slurm)
set_tests_properties(app.slurm_cluster_stop PROPERTIES FIXTURES_CLEANUP slurm_cluster LABELS slurm)
gtest_discover_tests(test_app_sweep_slurm TEST_PREFIX "app." DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300
  FIXTURES_REQUIRED slurm_cluster LABELS slurm RESOURCE_LOCK slurm_cluster
  ENVIRONMENT "PURKINJE_SLURM_CLUSTER=${slurm_cluster}" SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")

# The stiffness estimator against analytic plants (a link under a PD, with a series spring, a
# 2-link arm, a driven mass-spring-damper) and the position PID's gain rule against its analytic
# reason (critical damping, Routh-Hurwitz); about a second.
add_executable(test_app_stiffness test_stiffness.cpp test_gain_rule.cpp)
target_link_libraries(test_app_stiffness PRIVATE purkinje::app GTest::gtest_main)
target_compile_definitions(test_app_stiffness PRIVATE PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_app_stiffness TEST_PREFIX "app." DISCOVERY_TIMEOUT 30)

# `experiment compliance --quick` (~50-60 s here at load 8-10): its tables against the stages' own CSV files.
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
