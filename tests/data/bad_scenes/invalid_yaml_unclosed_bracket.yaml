# expect-line: 8
# expect: invalid YAML
version: 1
name: bad_unclosed_bracket
frames: 2
world:
  - mesh: assets/primitives/box.obj
    transform: {position_m: [10, 0, 0, scale: 1}
