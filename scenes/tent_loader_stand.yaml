# Construction tent, stationary rig: a wheel loader parked at 14 m, a worker stands
# beside it and another walks past.
version: 1
name: tent_loader_stand
seed: 301
frames: 40
frame_rate_hz: 10
tags: {environment: tent, motion: stationary, visibility: clear, action: stand}

world:
  - mesh: assets/environments/tent.glb
    material: fabric
  - mesh: assets/props/wheel_loader.glb
    material: metal
    transform: {position_m: [15, -3, 0], rpy_deg: [0, 0, 10]}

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
  - {model: humanoid, height_m: 1.8, action: stand, position_m: [12, 0.5, 0], heading_deg: 200}
  - model: humanoid
    height_m: 1.7
    action: walk
    phase_s: 0.0
    path:
      - {t_s: 0, position_m: [6, 4, 0]}
      - {t_s: 5.7, position_m: [6, -4, 0]}
