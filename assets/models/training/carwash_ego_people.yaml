# Training variations: the car wash seen from the moving rig (carwash_walk_ego) with other people: walkers
# crossing at 9-20 m, people standing, crouching and lying at the bay's sides, pairs.
# A split group of its own (the sweep's name), apart from its base scene's.
version: 1
base: ../../../scenes/carwash_walk_ego.yaml
frames: 50
vary:
  - key: people
    values:
      - [{model: humanoid, height_m: 1.8, action: walk, phase_s: 0.0, path: [{t_s: 0, position_m: [9, 3, 0]}, {t_s: 4.0, position_m: [9, -3, 0]}]}]
      - [{model: humanoid, height_m: 1.65, action: walk, phase_s: 0.3, path: [{t_s: 0, position_m: [18, -3, 0]}, {t_s: 5.0, position_m: [18, 2.5, 0]}]}]
      - [{model: humanoid, height_m: 1.75, action: stand, position_m: [12, 2.2, 0], heading_deg: 200}]
      - [{model: humanoid, height_m: 1.7, action: crouch, position_m: [15, -2.0, 0], heading_deg: 150}]
      - [{model: humanoid, height_m: 1.78, action: lie, position_m: [11, 1.5, 0], heading_deg: 90}]
      - [{model: humanoid, height_m: 1.72, action: walk, phase_s: 0.0, path: [{t_s: 0, position_m: [20, 0, 0]}, {t_s: 6.0, position_m: [12, 0, 0]}]}, {model: humanoid, height_m: 1.6, action: stand, position_m: [16, -2.5, 0], heading_deg: 170}]
      - [{model: humanoid, height_m: 1.85, action: run, phase_s: 0.2, path: [{t_s: 0, position_m: [10, -2, 0]}, {t_s: 5.0, position_m: [16, -2, 0]}]}]
      - []
    label: people
