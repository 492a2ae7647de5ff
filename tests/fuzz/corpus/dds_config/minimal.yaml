domain_id: 7
state_topic: rt/robot/joint_states
command_topic: rt/robot/limb/left/joint_command
joint_names: [left_s0, left_s1]
effort_limit_nm: [50, 50]
