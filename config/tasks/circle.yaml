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
  cerebellar: {pipeline: auto}
  position: {}
  hold: {}
