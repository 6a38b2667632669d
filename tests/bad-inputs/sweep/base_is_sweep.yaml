# The base is itself a sweep file (good.yaml), not a scene.
version: 1
base: good.yaml
vary:
  - key: frames
    values: [5]
    label: f
