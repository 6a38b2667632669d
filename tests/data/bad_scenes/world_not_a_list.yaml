# expect-line: 6
# expect: world: expected a list, got a mapping
version: 1
name: bad_world_map
frames: 2
world: {mesh: assets/primitives/box.obj}
