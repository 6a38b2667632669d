description: >-
  Person ids in the thermal camera frame (labels.png, 16-bit), compared as data before any
  colour mapping: one walking person at 8 m in front of a parked machine, frame 2 of 3.
scene: scene.yaml
frames: 3
frame: 2
seed: 11
output: labels
tolerance: {threshold: 0, max_fraction: 0}
