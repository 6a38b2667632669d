# A vary entry without values.
version: 1
base: base_ok.yaml
frames: 5
vary:
  - key: people[0].position_m[0]
    values: []
    label: distance_m
