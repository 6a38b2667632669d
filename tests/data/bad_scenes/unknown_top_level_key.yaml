# expect-line: 6
# expect: unknown key 'frame_rate'
version: 1
name: bad_unknown_top_key
frames: 2
frame_rate: 10
world:
  - mesh: assets/primitives/box.obj
    material: concrete
    transform: {position_m: [10, 0, 0], scale: 1}
