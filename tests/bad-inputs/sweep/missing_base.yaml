# The base scene does not exist.
version: 1
base: no_such_scene.yaml
frames: 5
vary:
  - key: people[0].position_m[0]
    values: [5, 10]
    label: distance_m
