# expect-line: 9
# expect: world[0].transform.position_m: expected a list of 3 numbers
version: 1
name: bad_scalar_for_vec3
frames: 2
world:
  - mesh: assets/primitives/box.obj
    material: concrete
    transform: {position_m: 10, scale: 1}
