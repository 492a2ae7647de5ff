domain_id: 300
state_topic: ""
command_topic: rt/robot/joint_states
joint_names: [left_s0, left_s0]
effort_limit_nm: [50]
qos: {reliability: sometimes, history_depth: -1}
modes: [velocity]
cyclonedds_uri: ../no/such/file.xml
approach: {max_speed_rad_s: 0}
sim_robot: {rate_hz: 0, command_timeout_s: -1, gravity_compensation: maybe}
unknown_key: 1
