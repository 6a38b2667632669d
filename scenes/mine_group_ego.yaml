# Mine drift, the rig drives in at 1 m/s: a group of three (standing, crouching,
# walking away) 14-20 m ahead.
version: 1
name: mine_group_ego
seed: 102
frames: 40
frame_rate_hz: 10
tags: {environment: mine, motion: ego-motion, visibility: clear, action: group}

world:
  - mesh: assets/environments/mine.glb
    material: rock

ego:
  trajectory:
    - {t_s: 0.0, position_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
    - {t_s: 6.0, position_m: [6, 0, 0], rpy_deg: [0, 0, 0]}

sensors:
  radar:
    preset: hugin-a3
    mount: {position_m: [0.5, 0, 1.5], rpy_deg: [0, 0, 0]}
  thermal:
    width_px: 640
    height_px: 512
    hfov_deg: 45
    mount: {position_m: [0.5, 0.05, 1.45]}
  camera:
    width_px: 640
    height_px: 512
    hfov_deg: 60
    mount: {position_m: [0.5, -0.05, 1.45]}

people:
  - {model: humanoid, height_m: 1.75, action: stand, position_m: [16, 1.0, 0], heading_deg: 190}
  - {model: humanoid, height_m: 1.68, action: crouch, position_m: [18, -1.2, 0], heading_deg: 170}
  - model: humanoid
    height_m: 1.82
    action: walk
    phase_s: 0.4
    path:
      - {t_s: 0, position_m: [14, 0, 0]}
      - {t_s: 6, position_m: [22.4, 0, 0]}
