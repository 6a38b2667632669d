# Construction tent, clear reference of tent_dust_stand.yaml: the same worker at 9 m,
# no dust.
version: 1
name: tent_dust_stand_clear
seed: 305
frames: 40
frame_rate_hz: 10
tags: {environment: tent, motion: stationary, visibility: clear, action: stand, group: tent_dust_stand}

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
