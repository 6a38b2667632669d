# No base scene.
version: 1
vary:
  - key: frames
    values: [5]
    label: f
