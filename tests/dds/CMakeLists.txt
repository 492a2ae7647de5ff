# DDS backend tests. Every one binds Cyclone to loopback through the shipped config and
# uses its own domain id, so parallel tests do not hear each other.
find_package(CycloneDDS REQUIRED)
set(dds_env "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/dds/cyclonedds-loopback.xml")

add_executable(purkinje_dds_tests test_dds_wire.cpp test_dds_hardware.cpp test_dds_partition.cpp test_dds_ros_graph.cpp)
target_link_libraries(purkinje_dds_tests PRIVATE
  purkinje::hal_dds purkinje_hal_dds_wire_headers CycloneDDS::ddsc GTest::gtest_main)
gtest_discover_tests(purkinje_dds_tests TEST_PREFIX "dds." PROPERTIES ENVIRONMENT "${dds_env}")

# Own executable: it replaces the global allocators.
add_executable(purkinje_dds_alloc_tests test_dds_rt_allocation.cpp)
target_link_libraries(purkinje_dds_alloc_tests PRIVATE purkinje::hal_dds purkinje_test_alloc_guard GTest::gtest_main)
gtest_discover_tests(purkinje_dds_alloc_tests TEST_PREFIX "dds.alloc." PROPERTIES ENVIRONMENT "${dds_env}")

add_executable(purkinje_dds_round_trip_tests test_dds_round_trip.cpp)
target_link_libraries(purkinje_dds_round_trip_tests PRIVATE purkinje::hal_dds GTest::gtest_main)
target_compile_definitions(purkinje_dds_round_trip_tests PRIVATE PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(purkinje_dds_round_trip_tests TEST_PREFIX "dds.round_trip." PROPERTIES ENVIRONMENT "${dds_env}")

# DDS Security end to end (docs/security.md): a throwaway PKI made with openssl, then the
# round trip authenticated and encrypted, and an unsecured peer left out.
find_program(PURKINJE_OPENSSL openssl)
if(PURKINJE_OPENSSL AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME dds.secure.round_trip
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/secure_round_trip.sh $<TARGET_FILE:purkinje_dds_round_trip_tests>
            ${PROJECT_SOURCE_DIR})
  set_tests_properties(dds.secure.round_trip PROPERTIES TIMEOUT 120)
endif()

# The loop over DDS: stale state held and resumed.
add_executable(purkinje_dds_loop_tests test_dds_stale_loop.cpp)
target_link_libraries(purkinje_dds_loop_tests PRIVATE purkinje::rt_core purkinje::hal_dds GTest::gtest_main)
gtest_discover_tests(purkinje_dds_loop_tests TEST_PREFIX "dds.loop." PROPERTIES ENVIRONMENT "${dds_env}")
add_subdirectory(fastdds)
