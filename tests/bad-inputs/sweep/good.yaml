# A valid sweep (not itself a case): the checkpoint cases use it.
version: 1
base: base_ok.yaml
frames: 5
vary:
  - key: people[0].position_m[0]
    values: [6, 9]
    label: distance_m
