# The paper's circle for this arm, written by `purkinje trajectory`: the hand's path
# (circle_xyz.txt, base frame) in joint space by inverse kinematics, the hand's orientation held.
# Paths are relative to this file's folder.
name: circle
arm: ../hexa6.yaml
trajectory:
  position: circle_position.txt
  velocity: circle_velocity.txt
  sample_period_s: 0.002
  samples_per_trial: 1000
trials:
  count: 500          # the paper's
  order: sequential
seed: 1234
metrics:
  aligned_delay_s: 0.05   # the paper's cerebellar MAE: actual vs desired one efferent delay earlier
perturbations: []
controller: position
controllers:
  position: {}
  hold: {}
