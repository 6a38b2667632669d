# Recall against range: one miner standing in the clear mine drift, moved from 5 m to 40 m.
version: 1
base: ../mine_smoke_stand_clear.yaml
frames: 12
vary:
  - key: people[0].position_m[0]
    values: [5, 10, 15, 20, 25, 30, 35, 40]
    label: distance_m
