# The paper's first task: a 120 mm radius circle in the horizontal plane, 2 s per trial,
# repeated so the cerebellum can learn (Sec. III-A, Fig. 4, Table III).
# Paths are relative to this file's folder.
name: circle
arm: ../arm/baxter_left.yaml
trajectory:
  position: ../trajectories/horizontalCircle_1000samples_2seconds_r12_position.txt
  velocity: ../trajectories/horizontalCircle_1000samples_2seconds_r12_velocity.txt
  sample_period_s: 0.002
  samples_per_trial: 1000
trials:
  count: 500          # the paper's 1000 s
  order: sequential
seed: 1234
metrics:
  aligned_delay_s: 0.05   # the paper's cerebellar MAE: actual vs desired one efferent delay earlier
# Perturbations by trial, 0-based inclusive ranges, e.g. the paper's payload test:
#   - {type: payload, trials: [300, 349], mass_kg: 0.5, rod_length_m: 0.3}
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
