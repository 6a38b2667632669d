# expect-line: 8
# expect: world[1].mesh: no such file 'meshes/does_not_exist.obj'
version: 1
name: bad_missing_mesh
frames: 2
world:
  - mesh: assets/primitives/box.obj
  - mesh: meshes/does_not_exist.obj
    material: concrete
