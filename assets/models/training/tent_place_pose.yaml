# Training variations: the worker of tent_loader_stand at four places in the tent and four
# poses (16 sequences), the loader and the walking worker as in the library scene.
version: 1
base: ../../../scenes/tent_loader_stand.yaml
frames: 50
vary:
  - key: people[0].position_m
    values: [[8, 2.5, 0], [14, -2.0, 0], [18, 1.5, 0], [24, -1.0, 0]]
    label: position_m
  - key: people[0].action
    values: [stand, crouch, lie, walk]
