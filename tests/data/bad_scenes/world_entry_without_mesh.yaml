# expect-line: 8
# expect: missing required key 'world[1].mesh'
version: 1
name: bad_world_without_mesh
frames: 2
world:
  - mesh: assets/primitives/box.obj
  - material: concrete
    transform: {position_m: [10, 0, 0]}
