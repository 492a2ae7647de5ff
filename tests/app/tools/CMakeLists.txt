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

# `ctl` against forked servers that spoof a run's socket: refused unless the run's own.
add_executable(test_app_ctl test_ctl.cpp)
target_link_libraries(test_app_ctl PRIVATE purkinje::app GTest::gtest_main)
gtest_discover_tests(test_app_ctl TEST_PREFIX "app." DISCOVERY_TIMEOUT 30)
