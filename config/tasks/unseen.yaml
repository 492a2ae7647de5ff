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
  cerebellar: {pipeline: auto}
  position: {}
  hold: {}
