# The second value (-1, line 7) is not a valid height.
version: 1
base: base_ok.yaml
frames: 5
vary:
  - key: people[0].height_m
    values: [1.7, -1]
    label: height_m
