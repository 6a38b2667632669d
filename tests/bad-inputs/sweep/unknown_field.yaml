# lable instead of label.
version: 1
base: base_ok.yaml
frames: 5
vary:
  - key: people[0].position_m[0]
    values: [5, 10]
    lable: distance_m
