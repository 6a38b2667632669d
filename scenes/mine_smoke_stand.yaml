# Mine drift in smoke (a fire further in), stationary rig: a miner stands at 10 m
# behind smoke from 3 m on; the thermal camera still sees him, the color camera not.
version: 1
name: mine_smoke_stand
seed: 107
frames: 40
frame_rate_hz: 10
tags: {environment: mine, motion: stationary, visibility: smoke, action: stand}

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
  - {model: humanoid, height_m: 1.75, action: stand, position_m: [10, -0.3, 0], heading_deg: 180}

particles:
  - type: smoke
    box_m: {min: [3, -2.5, 0], max: [22, 2.5, 4]}
    density: 1.0
    velocity_mps: [-0.2, 0, 0.05]
