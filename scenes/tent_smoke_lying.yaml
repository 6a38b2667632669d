# Construction tent filled with smoke, stationary rig: a person lies on the side at
# 9 m, another walks out of the smoke.
version: 1
name: tent_smoke_lying
seed: 303
frames: 40
frame_rate_hz: 10
tags: {environment: tent, motion: stationary, visibility: smoke, action: lie}

world:
  - mesh: assets/environments/tent.glb
    material: fabric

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
  - {model: humanoid, height_m: 1.72, action: lie_side, position_m: [9, 0.3, 0], heading_deg: 70}
  - model: humanoid
    height_m: 1.8
    action: walk
    phase_s: 0.0
    path:
      - {t_s: 0, position_m: [18, 1, 0]}
      - {t_s: 7, position_m: [8, 1, 0]}

particles:
  - type: smoke
    box_m: {min: [4, -6, 0], max: [20, 6, 5]}
    density: 1.0
    velocity_mps: [0, 0.2, 0.1]
