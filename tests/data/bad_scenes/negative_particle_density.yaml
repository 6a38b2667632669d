# expect-line: 11
# expect: particles[0].density: must lie in [0, 1000]
version: 1
name: bad_particle_density
frames: 2
world:
  - mesh: assets/primitives/box.obj
particles:
  - type: spray
    box_m: {min: [3, -6, 0], max: [6, 6, 4]}
    density: -0.5
