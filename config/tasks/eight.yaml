# The paper's second task: an eight-like path concentric to the circle, "radius" 120 mm,
# 2 s per trial; faster, steeper velocity changes than the circle (Sec. III-B, Fig. 5).
name: eight
arm: ../arm/baxter_left.yaml
trajectory:
  position: ../trajectories/eightTrajectory_1000samples_2seconds_r12_position.txt
  velocity: ../trajectories/eightTrajectory_1000samples_2seconds_r12_velocity.txt
  sample_period_s: 0.002
  samples_per_trial: 1000
trials:
  count: 500
  order: sequential
seed: 1234
metrics:
  aligned_delay_s: 0.05
perturbations: []
controller: cerebellar
controllers:
  # The network steps on a second core when there is one: the same numbers, bit for bit, faster.
  # The paper's six learned joints (w2 held by a PD) and its scales, stated: the defaults are the
  # arm's own (plugins/cerebellar/README.md, "Scales from the arm").
  cerebellar:
    pipeline: auto
    learned_joints: "left_s0 left_s1 left_e0 left_e1 left_w0 left_w1"
    dcn_torque_nm_per_spike: [0.75, 1.0, 0.375, 0.5, 0.05, 0.05]
    error_kp: [1.5, 2.0, 3.0, 2.0, 3.0, 3.0]
    error_kv: [1.5, 1.0, 3.0, 1.0, 3.0, 0.5]
    brake_kp: [20, 20, 20, 20, 3, 3]
    brake_kd: [5, 5, 5, 5, 1, 1]
  position: {}
  hold: {}
