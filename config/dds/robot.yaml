# The arm over DDS, as `purkinje run --hal dds` (the controller side) and `purkinje sim-robot`
# (the robot side) both read it. Defaults match a ROS 2 Baxter driver on rmw_cyclonedds.
# Paths are relative to this file's folder. See docs/dds.md.

# The robot's ROS 2 domain (0..232). Left out, $ROS_DOMAIN_ID is used as rmw uses it (unset:
# 0, which every ROS 2 machine on the network joins by default); set here, this key wins. A
# domain of our own keeps other graphs' traffic out; the backend also takes a DDS partition
# (below) and DDS Security through the Cyclone XML (cyclonedds-security.xml): docs/security.md.
# domain_id: 0

# Discovery as ROS 2 defines it: subnet | localhost | off | system_default, and static peers.
# Left out: $ROS_AUTOMATIC_DISCOVERY_RANGE (or Humble's ROS_LOCALHOST_ONLY=1) and
# $ROS_STATIC_PEERS, as rmw_cyclonedds reads them. localhost binds 127.0.0.1 and finds peers
# by unicast there.
# discovery_range: localhost
# static_peers: [192.168.1.20]

# DDS partition of both topics: only endpoints in the same partition match. Leave it out for
# the default partition, the one a stock ROS 2 driver (rmw_cyclonedds) uses.
# partition: purkinje

# Cyclone's own configuration (interfaces, peers). Leave it out to use $CYCLONEDDS_URI, or
# Cyclone's default (the first network interface, multicast discovery) when that is unset.
# $CYCLONEDDS_URI, when set, wins over this key. On one machine:
# cyclonedds_uri: cyclonedds-loopback.xml

# ROS 2 topic "/robot/joint_states" is DDS topic "rt/robot/joint_states".
state_topic: rt/robot/joint_states          # sensor_msgs/msg/JointState
command_topic: rt/robot/limb/left/joint_command  # baxter_core_msgs/msg/JointCommand

# The joints the controller drives, matched by name on the wire (Baxter's state carries head,
# both arms and grippers). Effort limits: baxter_description's URDF, N m.
joint_names: [left_s0, left_s1, left_e0, left_e1, left_w0, left_w1, left_w2]
effort_limit_nm: [50, 50, 50, 50, 15, 15, 15]

# reliable | best_effort; volatile | transient_local; keep-last depth.
qos: {reliability: reliable, durability: volatile, history_depth: 1}

# How often the robot publishes joint_states (Baxter: about 100 Hz; sim-robot publishes at it).
state_rate_hz: 500
# The controller side reports stale state after this many loop ticks without a fresh sample.
# Left out: three state periods (3 ticks at 500 Hz, 15 for a 100 Hz robot in a 500 Hz loop);
# a value below one state period plus one tick is refused (it would trip between two states).
# stale_after_ticks: 3
# How long `run --hal dds` waits for the first state before giving up.
wait_for_state_s: 10.0

# Command modes the robot offers and their JointCommand.mode values (POSITION=1, TORQUE=3).
modes: [position, torque]
position_mode_id: 1
torque_mode_id: 3

# Before the first trial `run --hal dds` moves the arm to the trajectory's start in POSITION
# mode (a cosine ramp, no joint faster than max_speed_rad_s) and lets it settle.
approach: {max_speed_rad_s: 0.5, settle_s: 1.0}

# Baxter adds its own gravity and S1-spring compensation to torque commands unless std_msgs/Empty
# comes on this topic faster than 5 Hz. true: sent while torque commands flow (the controller
# owns gravity, as in the paper's cerebellar runs); never in position mode. Left out: true when
# the arm file leaves gravity to the controller (gravity_compensation_in_torque_mode: false).
# suppress_gravity_compensation: true
gravity_suppression_topic: rt/robot/limb/left/suppress_gravity_compensation
gravity_suppression_rate_hz: 10

# The ROS 2 nodes each side announces on ros_discovery_info (`ros2 node list`, `ros2 node info`).
node_namespace: /
node_name: purkinje_controller
robot_node_name: purkinje_sim_robot

# std_msgs/Float64MultiArray for live plots (rqt_plot, PlotJuggler, Foxglove), published off the
# RT thread: <prefix>tracking_error_rad (reference - measured, rad, per joint) and <prefix>command
# (the command per joint: rad in position mode, N m in torque mode). prefix "" turns them off.
live_topics: {prefix: rt/purkinje/, rate_hz: 50}

# `purkinje sim-robot` only: the Simbody arm as the robot. Baxter holds position when no command
# came for command_timeout_s. gravity_compensation: Baxter's own, on torque commands, switched
# off while suppress_gravity_compensation is fed (absent: on, as Baxter; false: never).
# published_joints: the names each state carries (absent: the arm's; baxter.yaml lists Baxter's).
sim_robot:
  rate_hz: 500
  command_timeout_s: 0.2
