# Training variations: carwash_walk_ego's moving rig with people at the sides of the bay, where the
# base scene's walker is missed: walking along a wall, standing by it, crossing late.
# A split group of its own (the sweep's name), apart from its base scene's.
version: 1
base: ../../../scenes/carwash_walk_ego.yaml
frames: 50
vary:
  - key: people
    values:
      - [{model: humanoid, height_m: 1.74, action: walk, phase_s: 0.0, path: [{t_s: 0, position_m: [18, 3.2, 0]}, {t_s: 6.0, position_m: [11, 3.2, 0]}]}]
      - [{model: humanoid, height_m: 1.68, action: walk, phase_s: 0.4, path: [{t_s: 0, position_m: [10, -3.3, 0]}, {t_s: 5.0, position_m: [17, -3.3, 0]}]}]
      - [{model: humanoid, height_m: 1.8, action: stand, position_m: [17, -3.0, 0], heading_deg: 90}]
      - [{model: humanoid, height_m: 1.7, action: stand, position_m: [16, 3.3, 0], heading_deg: 250}]
      - [{model: humanoid, height_m: 1.76, action: walk, phase_s: 0.2, path: [{t_s: 2.0, position_m: [15, 3.5, 0]}, {t_s: 6.0, position_m: [15, -1.5, 0]}]}]
      - [{model: humanoid, height_m: 1.66, action: run, phase_s: 0.1, path: [{t_s: 0, position_m: [9, 3.4, 0]}, {t_s: 4.0, position_m: [19, 3.4, 0]}]}]
    label: people
