# Golden scene: a yard with a wall; one person stands facing the stationary rig at 10 m,
# slightly left. Small on purpose (320x256 cameras, hugin-a3 defaults).
version: 1
name: golden_yard_stand
seed: 12
frames: 3
frame_rate_hz: 10
tags: {environment: yard, motion: stationary, visibility: clear, action: stand}

world:
  - mesh: assets/primitives/plane.obj
    material: ground
    transform: {position_m: [15, 0, 0], scale: [40, 30, 1]}
  - mesh: assets/primitives/box.obj            # a wall behind the person
    material: concrete
    transform: {position_m: [18, 0, 0], scale: [0.3, 16, 3]}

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
    height_m: 1.7
    action: stand
    position_m: [10, 1, 0]
    heading_deg: 180
