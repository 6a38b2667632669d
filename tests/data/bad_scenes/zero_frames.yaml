# expect-line: 5
# expect: frames: must lie in [1, 10000000]
version: 1
name: bad_zero_frames
frames: 0
world:
  - mesh: assets/primitives/box.obj
