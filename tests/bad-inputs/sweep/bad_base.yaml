# The base scene is broken YAML: the error must name base_bad.yaml.
version: 1
base: base_bad.yaml
frames: 5
vary:
  - key: people[0].position_m[0]
    values: [5, 10]
    label: distance_m
