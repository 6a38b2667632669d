# The built-in scene of `radar4d run`: a mine drift in dust, stationary rig; a miner walks
# towards the radar from 16 m to 9 m, crossing the drift, through dust that fills it from 2 m on.
# It is held out of the scene library on purpose: the shipped model (assets/models/default/) was
# trained on a dataset generated from scenes/*.yaml, so this scenario is new to it.
version: 1
name: mine_dust_walk
seed: 602
frames: 40
frame_rate_hz: 10
tags: {environment: mine, motion: stationary, visibility: dust, action: walk}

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
  - model: humanoid
    height_m: 1.74
    action: walk
    phase_s: 0.2
    path:
      - {t_s: 0, position_m: [16, 1.2, 0]}
      - {t_s: 4, position_m: [9, -1.0, 0]}

particles:
  - type: dust
    box_m: {min: [2, -2.5, 0], max: [25, 2.5, 4]}
    density: 1.0
    velocity_mps: [0.3, 0, 0]
