# Construction tent, the rig drives in at 1 m/s: a worker crouches at 10 m, a dummy
# stands at 16 m beside the loader.
version: 1
name: tent_crouch_ego
seed: 302
frames: 40
frame_rate_hz: 10
tags: {environment: tent, motion: ego-motion, visibility: clear, action: crouch}

world:
  - mesh: assets/environments/tent.glb
    material: fabric
  - mesh: assets/props/wheel_loader.glb
    material: metal
    transform: {position_m: [16, -3.5, 0], rpy_deg: [0, 0, 0]}

ego:
  trajectory:
    - {t_s: 0.0, position_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
    - {t_s: 6.0, position_m: [6, 0, 0], rpy_deg: [0, 0, 0]}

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
  - {model: humanoid, height_m: 1.76, action: crouch, position_m: [10, -0.5, 0], heading_deg: 160}
  - {model: humanoid, kind: dummy, height_m: 1.8, action: stand, position_m: [16, 1.0, 0], heading_deg: 180}
