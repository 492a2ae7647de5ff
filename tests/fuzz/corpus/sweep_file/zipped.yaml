task: ../tasks/circle.yaml
trials: 3
seeds: {from: 1, count: 2}
combine: zip
parameters:
  - {key: trials.order, values: [sequential, random_segment]}
  - {key: metrics.aligned_delay_s, values: [0.02, 0.1]}
