# The key path has an unclosed bracket.
version: 1
base: base_ok.yaml
frames: 5
vary:
  - key: people[0.position_m
    values: [5, 10]
    label: distance_m
