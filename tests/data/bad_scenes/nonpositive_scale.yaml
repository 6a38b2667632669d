# expect-line: 11
# expect: world[0].transform.scale: must be positive
version: 1
name: bad_scale
frames: 2
world:
  - mesh: assets/primitives/box.obj
    material: concrete
    transform:
      position_m: [10, 0, 0]
      scale: [1, 0, 1]
