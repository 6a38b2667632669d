# Car wash, stationary rig: a dummy stands in the lane at 7 m and a worker crouches
# by the brushes at 15 m.
version: 1
name: carwash_dummy_crouch
seed: 203
frames: 40
frame_rate_hz: 10
tags: {environment: carwash, motion: stationary, visibility: clear, action: dummy}

world:
  - mesh: assets/environments/carwash.glb
    material: concrete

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
  - {model: humanoid, kind: dummy, height_m: 1.8, action: stand, position_m: [7, 0, 0], heading_deg: 180}
  - {model: humanoid, height_m: 1.74, action: crouch, position_m: [15, 1.2, 0], heading_deg: 200}
