# expect-line: 10
# expect: particles[0].box_m: max must exceed min on every axis (axis y
version: 1
name: bad_particle_box
frames: 2
world:
  - mesh: assets/primitives/box.obj
particles:
  - type: dust
    box_m: {min: [3, 6, 0], max: [6, -6, 4]}
    density: 1.0
