# Training variations: a wheel loader parked in the mine drift of mine_walk_stationary (as a
# loader or an LHD would be), alone or with a miner walking or standing beside it.
# A split group of its own (the sweep's name).
version: 1
base: ../../../scenes/mine_walk_stationary.yaml
frames: 40
vary:
  - key: world
    values:
      - [{mesh: assets/environments/mine.glb, material: rock}, {mesh: assets/props/wheel_loader.glb, material: metal, transform: {position_m: [16, -1.0, 0], rpy_deg: [0, 0, 0]}}]
      - [{mesh: assets/environments/mine.glb, material: rock}, {mesh: assets/props/wheel_loader.glb, material: metal, transform: {position_m: [12, -1.2, 0], rpy_deg: [0, 0, 175]}}]
    label: loader
  - key: people
    values:
      - []
      - [{model: humanoid, height_m: 1.78, action: walk, phase_s: 0.0, path: [{t_s: 0, position_m: [20, 1.6, 0]}, {t_s: 6.0, position_m: [8, 1.6, 0]}]}]
      - [{model: humanoid, height_m: 1.7, action: stand, position_m: [8.5, 1.2, 0], heading_deg: 200}]
    label: people
