# Training variations: the far miner of mine_far_stationary moved over
# 8-40 m and three poses (a grid of 18 sequences). Ranges and places differ from the library
# scene's, so no variation copies a library sequence.
version: 1
base: ../../../scenes/mine_far_stationary.yaml
frames: 50
vary:
  - key: people[0].position_m
    values: [[8, 0.6, 0], [13, -0.9, 0], [18, 1.1, 0], [23, -0.3, 0], [28, 0.9, 0], [40, -0.6, 0]]
    label: position_m
  - key: people[0].action
    values: [stand, crouch, lie]
