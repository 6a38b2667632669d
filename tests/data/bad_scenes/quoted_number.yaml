# expect-line: 5
# expect: frames: expected an integer, got the string '4'
version: 1
name: quoted
frames: "4"
world:
  - mesh: assets/primitives/box.obj
