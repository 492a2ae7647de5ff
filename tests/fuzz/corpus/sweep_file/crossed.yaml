task: ../tasks/circle.yaml
controller: position
trials: 4
final_window_trials: 2
seeds: [1, 2]
combine: cross
parameters:
  - key: controllers.position.command_smoothing_s
    values: [0.0, 0.1]
  - key: arm.sea.stiffness_scale
    range: {from: 0.5, to: 2, count: 3}
slurm:
  cpus_per_stage: 1
  memory: 2G
  time: "00:10:00"
  max_running: 2
  options: [--partition=short]
