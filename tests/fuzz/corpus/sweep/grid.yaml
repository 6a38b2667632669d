version: 1
base: base.yaml
vary:
  - key: people[0].action
    values: [stand, lie]
  - key: particles[0].density
    values: [0, 2.5]
    shown: ['none', 'dense']
