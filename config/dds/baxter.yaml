# A real Baxter (left arm) through a ROS 2 bridge of its topics, as `purkinje run --hal dds`
# reads it; `purkinje sim-robot --config config/dds/baxter.yaml` stands in for the robot the
# same way (100 Hz state, the full joint list, its gravity compensation). Step by step:
# docs/dds.md, "A real Baxter". Paths are relative to this file's folder.

# Left out: $ROS_DOMAIN_ID (as rmw). Give the robot a domain of its own on a shared network.
# domain_id: 42

state_topic: rt/robot/joint_states
command_topic: rt/robot/limb/left/joint_command
joint_names: [left_s0, left_s1, left_e0, left_e1, left_w0, left_w1, left_w2]
effort_limit_nm: [50, 50, 50, 50, 15, 15, 15]
qos: {reliability: reliable, durability: volatile, history_depth: 1}

# Baxter publishes joint_states at about 100 Hz: the stale rule follows (three state periods,
# 15 ticks of a 500 Hz loop; fewer than 6 is refused).
state_rate_hz: 100
wait_for_state_s: 10.0

modes: [position, torque]
position_mode_id: 1
torque_mode_id: 3

# The cerebellum learns gravity itself (the arm file's gravity_compensation_in_torque_mode:
# false), so Baxter's own compensation is suppressed while torque commands flow; a position
# command (the approach, the loop's hold after a fault) lets it come back within 0.2 s.
gravity_suppression_topic: rt/robot/limb/left/suppress_gravity_compensation
gravity_suppression_rate_hz: 10

node_name: purkinje_controller
robot_node_name: purkinje_sim_robot
live_topics: {prefix: rt/purkinje/, rate_hz: 50}

approach: {max_speed_rad_s: 0.3, settle_s: 2.0}

# sim-robot as this Baxter: steps at 1 kHz (Baxter's real-time loop), publishes at 100 Hz with
# head, torso, both arms and grippers, adds its gravity compensation unless suppressed.
sim_robot:
  rate_hz: 1000
  command_timeout_s: 0.2
  published_joints: [head_nod, head_pan, left_e0, left_e1, left_s0, left_s1, left_w0, left_w1, left_w2,
                     l_gripper_l_finger_joint, l_gripper_r_finger_joint, right_e0, right_e1, right_s0, right_s1,
                     right_w0, right_w1, right_w2, r_gripper_l_finger_joint, r_gripper_r_finger_joint, torso_t0]
