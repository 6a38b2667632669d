# Training variations: the spray curtain of carwash_spray_stand at other densities, with nobody in
# the hall (spray alone is not a person), a worker walking down the lane towards the rig, and two
# workers behind the spray (6 sequences). The library has one spray scene; these let spray be in
# Train, Validation and Test when a split is stratified by visibility.
# A split group of its own (the sweep's name), apart from its base scene's.
version: 1
base: ../../../scenes/carwash_spray_stand.yaml
frames: 40
vary:
  - key: particles[0].density
    values: [0.5, 2.0]
  - key: people
    values:
      - []
      - [{model: humanoid, height_m: 1.72, action: walk, phase_s: 0.1, path: [{t_s: 0, position_m: [17, -1.2, 0]}, {t_s: 4.0, position_m: [11.5, -1.2, 0]}]}]
      - [{model: humanoid, height_m: 1.81, action: stand, position_m: [12.5, 2.2, 0], heading_deg: 200},
         {model: humanoid, height_m: 1.65, action: crouch, position_m: [15, -2.0, 0], heading_deg: 160}]
    label: people
