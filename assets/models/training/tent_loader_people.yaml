# Training variations: the wheel loader of tent_climb_loader with people around it instead of the climber:
# beside it, in front, behind, crouching at a wheel, and none (the loader alone).
# A split group of its own (the sweep's name), apart from its base scene's.
version: 1
base: ../../../scenes/tent_climb_loader.yaml
frames: 50
vary:
  - key: people
    values:
      - [{model: humanoid, height_m: 1.75, action: stand, position_m: [10.5, -2.2, 0], heading_deg: 180}]
      - [{model: humanoid, height_m: 1.7, action: crouch, position_m: [10.8, 2.6, 0], heading_deg: 200}]
      - [{model: humanoid, height_m: 1.8, action: walk, phase_s: 0.0, path: [{t_s: 0, position_m: [9, -3, 0]}, {t_s: 5.0, position_m: [9, 3, 0]}]}]
      - [{model: humanoid, height_m: 1.68, action: stand, position_m: [15.5, 1.5, 0], heading_deg: 180}]
      - [{model: humanoid, height_m: 1.76, action: lie, position_m: [9.5, -1.0, 0], heading_deg: 90}]
      - [{model: humanoid, height_m: 1.72, action: walk, phase_s: 0.5, path: [{t_s: 0, position_m: [14, 3.5, 0]}, {t_s: 5.0, position_m: [8, 3.0, 0]}]}, {model: humanoid, height_m: 1.82, action: stand, position_m: [11.0, -2.4, 0], heading_deg: 160}]
      - []
    label: people
