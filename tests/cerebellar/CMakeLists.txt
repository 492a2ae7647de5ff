# The cerebellar network and controller. Fast tests in one executable; the paper-size
# allocation guard in its own (it replaces the global allocator).
add_executable(test_cerebellar
  test_lif_neuron.cpp
  test_network.cpp
  test_coding.cpp
  test_weights_file.cpp
  test_controller.cpp
  test_memory_need.cpp
  test_pipeline.cpp
)
target_link_libraries(test_cerebellar PRIVATE purkinje_cerebellum GTest::gtest_main)
gtest_discover_tests(test_cerebellar TEST_PREFIX "cerebellar." DISCOVERY_TIMEOUT 60)

add_executable(test_cerebellar_realtime test_controller_realtime.cpp)
target_link_libraries(test_cerebellar_realtime PRIVATE purkinje_cerebellum purkinje_test_alloc_guard GTest::gtest_main)
gtest_discover_tests(test_cerebellar_realtime TEST_PREFIX "cerebellar." DISCOVERY_TIMEOUT 60)

# The fast engine against the reference, side by side (seconds).
add_executable(test_cerebellar_fast test_fast_network.cpp)
target_link_libraries(test_cerebellar_fast PRIVATE purkinje_cerebellum GTest::gtest_main)
gtest_discover_tests(test_cerebellar_fast TEST_PREFIX "cerebellar." DISCOVERY_TIMEOUT 60)
