# A second DDS implementation against ours: a Fast DDS 2.9 participant (Debian libfastrtps-dev,
# types from our IDL by fastddsgen) that plays a ROS 2 node. Test-only: `scripts/setup test`
# installs both (scripts/install-deps.sh --test); nothing we ship links Fast DDS. Left out
# when they are missing (and when cross-compiling), with a note.
find_package(fastrtps QUIET)
find_program(PURKINJE_FASTDDSGEN fastddsgen)
if(NOT fastrtps_FOUND OR NOT PURKINJE_FASTDDSGEN OR CMAKE_CROSSCOMPILING)
  message(STATUS "Fast DDS interop test left out (needs libfastrtps-dev and fastddsgen: scripts/install-deps.sh --test)")
  return()
endif()

set(idl_dir ${PROJECT_SOURCE_DIR}/hal/dds/idl)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/types)
set(fastdds_types
  builtin_interfaces/msg/Time std_msgs/msg/Header std_msgs/msg/MultiArrayDimension std_msgs/msg/MultiArrayLayout
  std_msgs/msg/Float64MultiArray sensor_msgs/msg/JointState baxter_core_msgs/msg/JointCommand
  rmw_dds_common/msg/Gid rmw_dds_common/msg/NodeEntitiesInfo rmw_dds_common/msg/ParticipantEntitiesInfo)
set(fastdds_sources)
foreach(type ${fastdds_types})
  get_filename_component(folder ${type} DIRECTORY)
  set(out ${gen_dir}/${type}.cxx ${gen_dir}/${type}PubSubTypes.cxx)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}/${folder}
    COMMAND ${PURKINJE_FASTDDSGEN} -replace -d ${gen_dir}/${folder} -I ${idl_dir} ${idl_dir}/${type}.idl > /dev/null
    DEPENDS ${idl_dir}/${type}.idl
    COMMENT "fastddsgen ${type}.idl")
  list(APPEND fastdds_sources ${out})
endforeach()

add_executable(purkinje_fastdds_tests test_fastdds_node.cpp ${fastdds_sources})
target_include_directories(purkinje_fastdds_tests PRIVATE ${gen_dir} ${PROJECT_SOURCE_DIR}/tests/support)
# The generated code is Fast DDS's, not ours: its warnings are not ours to fix.
set_source_files_properties(${fastdds_sources} PROPERTIES COMPILE_OPTIONS "-w")
target_link_libraries(purkinje_fastdds_tests PRIVATE fastrtps fastcdr GTest::gtest_main)
target_compile_definitions(purkinje_fastdds_tests PRIVATE
  PURKINJE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PURKINJE_PROGRAM="$<TARGET_FILE:purkinje>")
add_dependencies(purkinje_fastdds_tests purkinje)
if(TARGET purkinje_controller_position)
  add_dependencies(purkinje_fastdds_tests purkinje_controller_position)
endif()
# Label fastdds: left out of the asan run, where Debian's libfastrtps 2.9 (a test-only peer,
# not built with the sanitizers) reports its own new-delete-type-mismatch in ~RTPSReader.
gtest_discover_tests(purkinje_fastdds_tests TEST_PREFIX "dds.fastdds." DISCOVERY_TIMEOUT 30 PROPERTIES
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/dds/cyclonedds-loopback.xml" TIMEOUT 240
  LABELS fastdds)
