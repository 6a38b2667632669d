# Mine drift, clear reference of mine_mist_walk.yaml: the same miner walking from 18 m
# to 8 m, no mist.
version: 1
name: mine_mist_walk_clear
seed: 106
frames: 40
frame_rate_hz: 10
tags: {environment: mine, motion: stationary, visibility: clear, action: walk, group: mine_mist_walk}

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
    height_m: 1.78
    action: walk
    phase_s: 0.0
    path:
      - {t_s: 0, position_m: [18, 0, 0]}
      - {t_s: 7.1, position_m: [8, 0, 0]}
