# Training variations: the forest seen from the moving rig (forest_far_ego) with people at 10-28 m instead of
# 30-40 m: standing, walking, crouching, lying, pairs.
# A split group of its own (the sweep's name), apart from its base scene's.
version: 1
base: ../../../scenes/forest_far_ego.yaml
frames: 50
vary:
  - key: people
    values:
      - [{model: humanoid, height_m: 1.8, action: stand, position_m: [12, 1.0, 0], heading_deg: 180}]
      - [{model: humanoid, height_m: 1.7, action: walk, phase_s: 0.0, path: [{t_s: 0, position_m: [16, -3, 0]}, {t_s: 5.0, position_m: [16, 2, 0]}]}]
      - [{model: humanoid, height_m: 1.75, action: crouch, position_m: [20, -1.0, 0], heading_deg: 170}]
      - [{model: humanoid, height_m: 1.78, action: lie, position_m: [14, 0.5, 0], heading_deg: 90}]
      - [{model: humanoid, height_m: 1.66, action: walk, phase_s: 0.3, path: [{t_s: 0, position_m: [26, 2, 0]}, {t_s: 6.0, position_m: [20, 2, 0]}]}, {model: humanoid, height_m: 1.84, action: stand, position_m: [24, -1.5, 0], heading_deg: 190}]
      - [{model: humanoid, height_m: 1.72, action: stand, position_m: [28, 0.0, 0], heading_deg: 180}]
      - [{model: humanoid, height_m: 1.8, action: run, phase_s: 0.1, path: [{t_s: 0, position_m: [10, 2, 0]}, {t_s: 4.0, position_m: [14, -2, 0]}]}]
      - []
    label: people
