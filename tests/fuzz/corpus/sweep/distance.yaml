version: 1
base: base.yaml
frames: 3
vary:
  - key: people[0].position_m[0]
    values: [5, 10, 20]
    label: distance_m
