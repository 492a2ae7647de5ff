# Beyond the paper: learning a trajectory the network never saw, a joint-space Lissajous
# figure (formula in ../trajectories/README.md), 2 s per trial, with the paper's parameters.
# Paths are relative to this file's folder.
name: unseen
arm: ../arm/baxter_left.yaml
trajectory:
  position: ../trajectories/unseen_lissajous_1000samples_2seconds_position.txt
  velocity: ../trajectories/unseen_lissajous_1000samples_2seconds_velocity.txt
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
