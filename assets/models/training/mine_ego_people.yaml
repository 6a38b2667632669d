# Training variations: the mine drift seen from the moving rig (mine_group_ego) with one or two miners at
# other places and poses, and none.
# A split group of its own (the sweep's name), apart from its base scene's.
version: 1
base: ../../../scenes/mine_group_ego.yaml
frames: 50
vary:
  - key: people
    values:
      - [{model: humanoid, height_m: 1.75, action: stand, position_m: [11, -1.2, 0], heading_deg: 180}]
      - [{model: humanoid, height_m: 1.7, action: crouch, position_m: [14, 1.3, 0], heading_deg: 200}]
      - [{model: humanoid, height_m: 1.78, action: lie, position_m: [17, 0.2, 0], heading_deg: 90}]
      - [{model: humanoid, height_m: 1.82, action: walk, phase_s: 0.0, path: [{t_s: 0, position_m: [24, 1.0, 0]}, {t_s: 6.0, position_m: [15, 1.0, 0]}]}]
      - [{model: humanoid, height_m: 1.68, action: walk, phase_s: 0.4, path: [{t_s: 0, position_m: [12, -1.5, 0]}, {t_s: 4.0, position_m: [12, 1.5, 0]}]}, {model: humanoid, height_m: 1.76, action: stand, position_m: [20, -1.0, 0], heading_deg: 170}]
      - [{model: humanoid, height_m: 1.74, action: stand, position_m: [26, 0.8, 0], heading_deg: 180}]
      - [{model: humanoid, height_m: 1.8, action: run, phase_s: 0.0, path: [{t_s: 0, position_m: [10, 0.5, 0]}, {t_s: 4.0, position_m: [18, 0.5, 0]}]}]
      - []
    label: people
