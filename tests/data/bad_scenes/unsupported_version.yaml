# expect-line: 3
# expect: unsupported scene version '2'
version: 2
name: bad_version
frames: 2
world:
  - mesh: assets/primitives/box.obj
