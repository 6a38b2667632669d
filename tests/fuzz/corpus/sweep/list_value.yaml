version: 1
base: base.yaml
vary:
  - key: ego.trajectory[1].position_m
    values: [[0, 0, 0], [5, 0, 0]]
    shown: [0, 1]
