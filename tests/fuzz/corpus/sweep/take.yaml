version: 1
base: base.yaml
vary:
  - key: people
    take: [1, 2]
    label: people
