# The paper's third task: eight reaching movements from one starting point, 2 s each
# (1 s out, 1 s back), played in a random order (Sec. III-C, Fig. 6, Table IV).
name: target_reaching
arm: ../arm/baxter_left.yaml
trajectory:
  position: ../trajectories/positions_target_reaching_1_0s_0_0s.txt
  velocity: ../trajectories/velocity_target_reaching_1_0s_0_0s.txt
  sample_period_s: 0.002
  samples_per_trial: 1000
trials:
  count: 1000         # the paper's 2000 s
  order: random_segment
  segments: 8         # the file holds the 8 movements back to back, 1000 samples each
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
