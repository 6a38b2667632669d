# Construction tent, stationary rig: a worker climbs the wheel loader's ladder at 11 m.
version: 1
name: tent_climb_loader
seed: 304
frames: 40
frame_rate_hz: 10
tags: {environment: tent, motion: stationary, visibility: clear, action: climb}

world:
  - mesh: assets/environments/tent.glb
    material: fabric
  - mesh: assets/props/wheel_loader.glb
    material: metal
    transform: {position_m: [12, 0.8, 0], rpy_deg: [0, 0, 0]}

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
    height_m: 1.75
    action: climb
    phase_s: 0.0
    heading_deg: 90
    path:
      - {t_s: 0, position_m: [11.6, -0.9, 0]}
      - {t_s: 4, position_m: [11.6, -0.9, 1.0]}
