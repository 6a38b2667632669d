# Lying against standing: the same miner at 10 m in the clear mine drift, in each pose.
version: 1
base: ../mine_smoke_stand_clear.yaml
frames: 12
vary:
  - key: people[0].action
    values: [stand, walk, crouch, lie, climb]
    label: action
