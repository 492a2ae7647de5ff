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
  cerebellar: {pipeline: auto}
  position: {}
  hold: {}
