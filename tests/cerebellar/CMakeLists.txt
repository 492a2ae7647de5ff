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
add_executable(test_cerebellar_fast test_fast_network.cpp test_vector_kernels.cpp)
target_link_libraries(test_cerebellar_fast PRIVATE purkinje_cerebellum GTest::gtest_main)
gtest_discover_tests(test_cerebellar_fast TEST_PREFIX "cerebellar." DISCOVERY_TIMEOUT 60)

# The pipeline's hand-over under ThreadSanitizer: the network built instrumented too, so a
# step's writes seen by the loop thread without the worker's release/acquire would be a race.
# Not with another sanitizer (they do not combine), nor under qemu (no shadow memory there).
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize" AND NOT CMAKE_CROSSCOMPILING)
  get_target_property(cerebellum_sources purkinje_cerebellum SOURCES)
  get_target_property(cerebellum_dir purkinje_cerebellum SOURCE_DIR)
  list(TRANSFORM cerebellum_sources PREPEND "${cerebellum_dir}/")
  add_executable(test_cerebellar_tsan test_pipeline.cpp ${cerebellum_sources})
  target_include_directories(test_cerebellar_tsan PRIVATE ${cerebellum_dir}/include)
  target_link_libraries(test_cerebellar_tsan PRIVATE purkinje::plugin_api GTest::gtest_main Threads::Threads)
  target_compile_options(test_cerebellar_tsan PRIVATE -fsanitize=thread -g)
  target_link_options(test_cerebellar_tsan PRIVATE -fsanitize=thread)
  gtest_discover_tests(test_cerebellar_tsan TEST_PREFIX "cerebellar.tsan."
    PROPERTIES ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1")
endif()
