# Golden scene: a concrete yard with a parked machine; one person walks across the view at
# 8 m in front of a stationary rig. Small on purpose (320x256 cameras, hugin-a3 defaults).
version: 1
name: golden_yard_walk
seed: 11
frames: 3
frame_rate_hz: 10
tags: {environment: yard, motion: stationary, visibility: clear, action: walk}

world:
  - mesh: assets/primitives/plane.obj
    material: ground
    transform: {position_m: [15, 0, 0], scale: [40, 30, 1]}
  - mesh: assets/primitives/box.obj            # a parked machine behind the person
    material: metal
    transform: {position_m: [14, -3, 0], rpy_deg: [0, 0, 15], scale: [3, 2, 2]}

ego:
  trajectory:
    - {t_s: 0.0, position_m: [0, 0, 0], rpy_deg: [0, 0, 0]}

sensors:
  radar:
    preset: hugin-a3
    mount: {position_m: [0.5, 0, 1.5], rpy_deg: [0, 0, 0]}
  thermal:
    width_px: 320
    height_px: 256
    hfov_deg: 45
    mount: {position_m: [0.5, 0.05, 1.45]}
  camera:
    width_px: 320
    height_px: 256
    hfov_deg: 60
    mount: {position_m: [0.5, -0.05, 1.45]}

people:
  - model: humanoid
    height_m: 1.78
    action: walk
    path:
      - {t_s: 0, position_m: [8, -1.5, 0]}
      - {t_s: 2, position_m: [8, 1.5, 0]}
