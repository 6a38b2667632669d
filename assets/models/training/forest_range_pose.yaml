# Training variations: the standing person of forest_far_ego moved over 10-40 m, standing,
# lying or crouching (15 sequences), with the rig driving as in the library scene.
version: 1
base: ../../../scenes/forest_far_ego.yaml
frames: 50
vary:
  - key: people[0].position_m
    values: [[10, 2.0, 0], [16, -1.2, 0], [22, 1.8, 0], [28, -2.2, 0], [40, 0.8, 0]]
    label: position_m
  - key: people[0].action
    values: [stand, lie, crouch]
