# The Cyclone DDS backend: a HAL backend, so it sees the HAL API and Cyclone only.
find_package(CycloneDDS REQUIRED)

# ROS 2's wire types, laid out as rosidl names them (pkg/msg/Type.idl). No XTypes type
# information: rmw_cyclonedds sends none, so matching rests on the type name.
set(idl_dir ${CMAKE_CURRENT_SOURCE_DIR}/idl)
idlc_generate(TARGET purkinje_dds_ros2_types NO_TYPE_INFO BASE_DIR ${idl_dir} INCLUDES ${idl_dir} FILES
  ${idl_dir}/builtin_interfaces/msg/Time.idl
  ${idl_dir}/std_msgs/msg/Header.idl
  ${idl_dir}/std_msgs/msg/Empty.idl
  ${idl_dir}/std_msgs/msg/MultiArrayDimension.idl
  ${idl_dir}/std_msgs/msg/MultiArrayLayout.idl
  ${idl_dir}/std_msgs/msg/Float64MultiArray.idl
  ${idl_dir}/rmw_dds_common/msg/Gid.idl
  ${idl_dir}/rmw_dds_common/msg/NodeEntitiesInfo.idl
  ${idl_dir}/rmw_dds_common/msg/ParticipantEntitiesInfo.idl
  ${idl_dir}/sensor_msgs/msg/JointState.idl
  ${idl_dir}/baxter_core_msgs/msg/JointCommand.idl)

add_library(purkinje_hal_dds STATIC
  src/dds_config.cpp
  src/ros_environment.cpp
  src/dds_entities.cpp
  src/joint_state_matching.cpp
  src/dds_hardware.cpp
  src/dds_robot_endpoint.cpp
  src/dds_round_trip.cpp)
target_include_directories(purkinje_hal_dds PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# LatestValue and SpscRing hand samples between the DDS threads and the RT thread.
target_link_libraries(purkinje_hal_dds
  PUBLIC purkinje::hal_api
  PRIVATE purkinje::lockfree purkinje_dds_ros2_types CycloneDDS::ddsc Threads::Threads)
add_library(purkinje::hal_dds ALIAS purkinje_hal_dds)

# The generated C headers alone, for tests that inspect the wire (the descriptors are
# compiled into purkinje_hal_dds).
add_library(purkinje_hal_dds_wire_headers INTERFACE)
target_include_directories(purkinje_hal_dds_wire_headers INTERFACE ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(purkinje_hal_dds_wire_headers purkinje_dds_ros2_types_generate)
