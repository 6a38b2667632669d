# Training variations: the person in the spray of carwash_spray_stand at four places and three
# poses (12 sequences).
version: 1
base: ../../../scenes/carwash_spray_stand.yaml
frames: 50
vary:
  - key: people[0].position_m
    values: [[6, -1.5, 0], [11, 1.8, 0], [15, -0.5, 0], [19, 2.5, 0]]
    label: position_m
  - key: people[0].action
    values: [stand, crouch, lie]
