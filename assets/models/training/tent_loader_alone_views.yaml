# Training variations: the wheel loader of tent_climb_loader with nobody near it, seen from several
# rig positions, and once with a worker standing far from it: a strong reflector that is not a
# person.
# A split group of its own (the sweep's name).
version: 1
base: ../../../scenes/tent_climb_loader.yaml
frames: 40
vary:
  - key: ego.trajectory
    values:
      - [{t_s: 0.0, position_m: [0, 0, 0], rpy_deg: [0, 0, 0]}]
      - [{t_s: 0.0, position_m: [4, 2, 0], rpy_deg: [0, 0, -10]}]
      - [{t_s: 0.0, position_m: [-3, -3, 0], rpy_deg: [0, 0, 12]}]
    label: rig
  - key: people
    values:
      - []
      - [{model: humanoid, height_m: 1.74, action: stand, position_m: [9, 4.5, 0], heading_deg: 200}]
    label: people
