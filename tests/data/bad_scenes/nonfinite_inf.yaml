# expect-line: 5
# expect: frame_rate_hz: expected a finite number, got 'inf'
version: 1
name: bad_inf
frame_rate_hz: inf
world:
  - mesh: assets/primitives/box.obj
