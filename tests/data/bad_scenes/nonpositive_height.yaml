# expect-line: 10
# expect: people[0].height_m: must lie in [0.3, 3.0]
version: 1
name: bad_height
frames: 2
world:
  - mesh: assets/primitives/box.obj
people:
  - model: humanoid
    height_m: -1.7
    position_m: [10, 0, 0]
