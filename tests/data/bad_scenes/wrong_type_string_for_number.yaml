# expect-line: 6
# expect: frame_rate_hz: expected a number, got 'fast'
version: 1
name: bad_string_for_number
frames: 2
frame_rate_hz: fast
world:
  - mesh: assets/primitives/box.obj
    material: concrete
