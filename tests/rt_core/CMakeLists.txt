# Plugins that are broken on purpose, kept out of the real plugin directory.
set(bad_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/bad_plugins)
set(bad_plugins)
foreach(bad bad_abi missing_entry throwing)
  add_library(purkinje_test_plugin_${bad} MODULE ${bad}_plugin.cpp)
  target_link_libraries(purkinje_test_plugin_${bad} PRIVATE purkinje::plugin_api)
  set_target_properties(purkinje_test_plugin_${bad} PROPERTIES
    OUTPUT_NAME ${bad} PREFIX "libpurkinje_" LIBRARY_OUTPUT_DIRECTORY ${bad_plugin_dir}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  list(APPEND bad_plugins purkinje_test_plugin_${bad})
endforeach()

set(plugin_dirs
  PURKINJE_TEST_PLUGIN_DIR="${PURKINJE_PLUGIN_OUTPUT_DIR}"
  PURKINJE_TEST_BAD_PLUGIN_DIR="${bad_plugin_dir}")

add_executable(purkinje_rt_core_tests
  test_spsc_ring.cpp
  test_latest_value.cpp
  test_tick_stats.cpp
  test_mock_hardware.cpp
  test_control_loop.cpp
  test_plugin_loader.cpp
  test_plugins.cpp
  test_telemetry_logger.cpp
  test_rt_setup.cpp
  test_command_guard.cpp
  test_controller_switch.cpp
  test_control_channel.cpp
  test_loop_faults.cpp
  test_estop.cpp
  test_load_while_running.cpp
  test_control_channel_deadlines.cpp
)
target_link_libraries(purkinje_rt_core_tests PRIVATE purkinje::rt_core purkinje::hal_mock GTest::gtest_main)
target_include_directories(purkinje_rt_core_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(purkinje_rt_core_tests PRIVATE ${plugin_dirs})
add_dependencies(purkinje_rt_core_tests purkinje_controller_hold purkinje_controller_position ${bad_plugins})
gtest_discover_tests(purkinje_rt_core_tests TEST_PREFIX "rt_core.")

# Own executable: it replaces the global allocators.
add_executable(purkinje_rt_alloc_tests test_rt_allocation.cpp test_switch_allocation.cpp test_stale_allocation.cpp
  test_estop_allocation.cpp)
target_link_libraries(purkinje_rt_alloc_tests PRIVATE
  purkinje::rt_core purkinje::hal_mock purkinje_test_alloc_guard GTest::gtest_main)
target_compile_definitions(purkinje_rt_alloc_tests PRIVATE ${plugin_dirs})
add_dependencies(purkinje_rt_alloc_tests purkinje_controller_hold purkinje_controller_position
  purkinje_controller_factory)
gtest_discover_tests(purkinje_rt_alloc_tests TEST_PREFIX "rt_core.alloc.")

# Two-thread stress of the lock-free primitives; again under ThreadSanitizer unless the
# build already carries another sanitizer (they do not combine).
add_executable(purkinje_rt_concurrency_tests test_concurrency.cpp)
target_link_libraries(purkinje_rt_concurrency_tests PRIVATE purkinje::rt_core GTest::gtest_main)
gtest_discover_tests(purkinje_rt_concurrency_tests TEST_PREFIX "rt_core.concurrency.")

# Not under qemu either: TSan cannot map its shadow memory in qemu-user's address space.
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize" AND NOT CMAKE_CROSSCOMPILING)
  add_executable(purkinje_rt_concurrency_tsan test_concurrency.cpp)
  # Header-only primitives: the includes suffice, nothing uninstrumented in between.
  target_link_libraries(purkinje_rt_concurrency_tsan PRIVATE purkinje::lockfree purkinje::types GTest::gtest_main Threads::Threads)
  target_compile_options(purkinje_rt_concurrency_tsan PRIVATE -fsanitize=thread -g)
  target_link_options(purkinje_rt_concurrency_tsan PRIVATE -fsanitize=thread)
  gtest_discover_tests(purkinje_rt_concurrency_tsan TEST_PREFIX "rt_core.tsan."
    PROPERTIES ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1")
endif()
