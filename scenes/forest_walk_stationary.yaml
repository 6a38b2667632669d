# Forest, stationary rig: a hiker walks towards the radar along the trail from 25 m
# to 8 m.
version: 1
name: forest_walk_stationary
seed: 401
frames: 40
frame_rate_hz: 10
tags: {environment: forest, motion: stationary, visibility: clear, action: walk}

world:
  - mesh: assets/environments/forest.glb
    material: ground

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
  - model: humanoid
    height_m: 1.76
    action: walk
    phase_s: 0.0
    path:
      - {t_s: 0, position_m: [25, 0.3, 0]}
      - {t_s: 12, position_m: [8.2, 0.3, 0]}
