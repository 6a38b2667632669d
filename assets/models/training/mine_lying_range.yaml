# Training variations: the two lying miners of mine_lying_dust moved together further into the
# dust (5 sequences).
version: 1
base: ../../../scenes/mine_lying_dust.yaml
frames: 50
vary:
  - key: people[0].position_m
    values: [[6, -0.6, 0], [14, 0.9, 0], [20, -0.4, 0], [26, 1.0, 0], [32, 0.0, 0]]
    label: lying_position_m
