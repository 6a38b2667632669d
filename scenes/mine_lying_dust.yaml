# Mine drift in dust, stationary rig: an injured miner lies on his back at 10 m, another
# face down at 16 m; a colleague stands beside them.
version: 1
name: mine_lying_dust
seed: 104
frames: 40
frame_rate_hz: 10
tags: {environment: mine, motion: stationary, visibility: dust, action: lie}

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
  - {model: humanoid, height_m: 1.8, action: lie, position_m: [10, 0.5, 0], heading_deg: 90}
  - {model: humanoid, height_m: 1.7, action: lie_prone, position_m: [16, -0.8, 0], heading_deg: 60}
  - {model: humanoid, height_m: 1.76, action: stand, position_m: [11, -1.5, 0], heading_deg: 160}

particles:
  - type: dust
    box_m: {min: [2, -2.5, 0], max: [25, 2.5, 4]}
    density: 1.0
    velocity_mps: [0.3, 0, 0]
