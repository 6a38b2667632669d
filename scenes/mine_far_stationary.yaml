# Mine drift, stationary rig: people far away, one standing at 35 m and one walking
# between 31 and 38 m.
version: 1
name: mine_far_stationary
seed: 103
frames: 40
frame_rate_hz: 10
tags: {environment: mine, motion: stationary, visibility: clear, action: far}

world:
  - mesh: assets/environments/mine.glb
    material: rock

ego:
  trajectory:
    - {t_s: 0.0, position_m: [0, 0, 0], rpy_deg: [0, 0, 0]}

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
  - {model: humanoid, height_m: 1.75, action: stand, position_m: [35, 0.8, 0], heading_deg: 180}
  - model: humanoid
    height_m: 1.75
    action: walk
    phase_s: 0.2
    path:
      - {t_s: 0, position_m: [31, -1.0, 0]}
      - {t_s: 5, position_m: [38, -1.0, 0]}
