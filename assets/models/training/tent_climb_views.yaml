# Training variations: the climber on the wheel loader's ladder (tent_climb_loader) seen from other
# rig positions: nearer, further, from the ladder's side, turned towards the loader (not from
# the far side, where the loader hides the climber).
# A split group of its own (the sweep's name), apart from its base scene's.
version: 1
base: ../../../scenes/tent_climb_loader.yaml
frames: 40
vary:
  - key: ego.trajectory
    values:
      - [{t_s: 0.0, position_m: [4, 0, 0], rpy_deg: [0, 0, 0]}]
      - [{t_s: 0.0, position_m: [-4, 0, 0], rpy_deg: [0, 0, 0]}]
      - [{t_s: 0.0, position_m: [1, -4, 0], rpy_deg: [0, 0, 15]}]
      - [{t_s: 0.0, position_m: [2, -2, 0], rpy_deg: [0, 0, 5]}]
      - [{t_s: 0.0, position_m: [-6, -2, 0], rpy_deg: [0, 0, 5]}]
      - [{t_s: 0.0, position_m: [0, -6, 0], rpy_deg: [0, 0, 25]}]
    label: rig
