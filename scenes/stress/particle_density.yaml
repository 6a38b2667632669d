# Dense particles: the construction tent's dust from none to four times the library's density,
# a worker standing at 9 m.
version: 1
base: ../tent_dust_stand.yaml
frames: 12
vary:
  - key: particles[0].density
    values: [0, 0.5, 1, 2, 4]
    label: particle_density
