# Training variations: carwash_spray_stand's worker in the spray seen from other rig positions on
# the apron (nearer the curtain, off the lane's axis, turned), each with another spray seed
# (6 sequences).
# A split group of its own (the sweep's name), apart from its base scene's.
version: 1
base: ../../../scenes/carwash_spray_stand.yaml
frames: 40
vary:
  - key: ego.trajectory
    values:
      - [{t_s: 0.0, position_m: [1.5, 0, 0], rpy_deg: [0, 0, 0]}]
      - [{t_s: 0.0, position_m: [0, 2.2, 0], rpy_deg: [0, 0, -12]}]
      - [{t_s: 0.0, position_m: [-2, -2.0, 0], rpy_deg: [0, 0, 8]}]
    label: rig
  - key: seed
    values: [211, 212]
