# expect-line: 10
# expect: unknown key 'world[0].transform.postion_m'
version: 1
name: bad_unknown_nested_key
frames: 2
world:
  - mesh: assets/primitives/box.obj
    material: concrete
    transform:
      postion_m: [10, 0, 0]
      scale: 1
