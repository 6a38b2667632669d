# Construction tent in dust, stationary rig: a worker stands at 9 m in a dust cloud that
# fills the tent from 3 m on (the paper's dust condition).
version: 1
name: tent_dust_stand
seed: 305
frames: 40
frame_rate_hz: 10
tags: {environment: tent, motion: stationary, visibility: dust, action: stand}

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
  - {model: humanoid, height_m: 1.78, action: stand, position_m: [9, 0.3, 0], heading_deg: 180}

particles:
  - type: dust
    box_m: {min: [3, -6, 0], max: [20, 6, 5]}
    density: 1.0
    velocity_mps: [0.2, 0.1, 0]
