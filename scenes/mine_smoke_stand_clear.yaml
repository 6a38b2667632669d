# Mine drift, clear reference of mine_smoke_stand.yaml: the same miner at 10 m,
# no smoke.
version: 1
name: mine_smoke_stand_clear
seed: 107
frames: 40
frame_rate_hz: 10
tags: {environment: mine, motion: stationary, visibility: clear, action: stand, group: mine_smoke_stand}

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
