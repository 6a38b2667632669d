# expect-line: 8
# expect: invalid YAML
version: 1
name: bad_indentation
frames: 2
world:
  - mesh: assets/primitives/box.obj
     material: concrete
