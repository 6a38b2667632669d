# The base scene has one person; people[3] does not exist.
version: 1
base: base_ok.yaml
frames: 5
vary:
  - key: people[3].position_m[0]
    values: [5, 10]
    label: distance_m
