# expect-line: 7
# expect: duplicate key 'seed'
version: 1
name: bad_duplicate
seed: 7
frames: 2
seed: 8
world:
  - mesh: assets/primitives/box.obj
