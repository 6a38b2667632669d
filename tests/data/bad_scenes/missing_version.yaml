# expect-line: 3
# expect: missing required key 'version'
name: bad_missing_version
frames: 2
world:
  - mesh: assets/primitives/box.obj
    material: concrete
