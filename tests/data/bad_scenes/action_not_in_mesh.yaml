# expect-line: 11
# expect: people[0].action: 'moonwalk' is not a clip of humanoid.glb
version: 1
name: bad_action
frames: 2
world:
  - mesh: assets/primitives/box.obj
people:
  - model: humanoid
    position_m: [10, 0, 0]
    action: moonwalk
