# Version 2 does not exist.
version: 2
base: base_ok.yaml
vary:
  - key: frames
    values: [5]
    label: f
