description: >-
  Apparent temperatures of the thermal camera (thermal.png, 16-bit, 0.01 K per count),
  compared as data: the walking person against the ground and the parked machine, frame 2 of 3.
scene: scene.yaml
frames: 3
frame: 2
seed: 11
output: thermal
tolerance: {threshold: 0, max_fraction: 0}
