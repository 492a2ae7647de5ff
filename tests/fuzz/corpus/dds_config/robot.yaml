# The arm over DDS, as `purkinje run --hal dds` (the controller side) and `purkinje sim-robot`
# (the robot side) both read it. Defaults match a ROS 2 Baxter driver on rmw_cyclonedds.
# Paths are relative to this file's folder. See docs/dds.md.

# ROS_DOMAIN_ID of the robot's ROS 2 graph (0..232). A domain of our own (not 0, which every
# ROS 2 machine on the network joins by default) keeps other graphs' traffic out; the backend
# also takes a DDS partition (below) and DDS Security through the Cyclone XML
# (cyclonedds-security.xml): see docs/security.md.
domain_id: 0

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

# The controller side reports stale state after this many ticks without a fresh sample.
stale_after_ticks: 3
# How long `run --hal dds` waits for the first state before giving up.
wait_for_state_s: 10.0

# Command modes the robot offers and their JointCommand.mode values (POSITION=1, TORQUE=3).
modes: [position, torque]
position_mode_id: 1
torque_mode_id: 3

# Before the first trial `run --hal dds` moves the arm to the trajectory's start in POSITION
# mode (a cosine ramp, no joint faster than max_speed_rad_s) and lets it settle.
approach: {max_speed_rad_s: 0.5, settle_s: 1.0}

# `purkinje sim-robot` only: the Simbody arm as the robot. Baxter holds position when no command
# came for command_timeout_s. gravity_compensation (torque mode): absent = the arm file's
# gravity_compensation_in_torque_mode.
sim_robot:
  rate_hz: 500
  command_timeout_s: 0.2
