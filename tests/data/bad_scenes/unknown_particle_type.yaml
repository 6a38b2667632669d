# expect-line: 9
# expect: particles[0].type: unknown particle type 'fog'
version: 1
name: bad_particle_type
frames: 2
world:
  - mesh: assets/primitives/box.obj
particles:
  - type: fog
    box_m: {min: [3, -6, 0], max: [6, 6, 4]}
