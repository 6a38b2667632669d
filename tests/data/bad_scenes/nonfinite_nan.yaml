# expect-line: 8
# expect: world[0].transform.position_m[1]: expected a finite number, got '.nan'
version: 1
name: bad_nan
frames: 2
world:
  - mesh: assets/primitives/box.obj
    transform: {position_m: [10, .nan, 0]}
