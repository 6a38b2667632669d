# A concrete yard: ground, walls, a parked machine, two people and a dummy; the radar rig
# drives slowly forward. The README's first command simulates this scene.
version: 1
name: yard_demo
seed: 7
frames: 20
frame_rate_hz: 10
tags: {environment: yard, motion: ego-motion, visibility: clear, action: mixed}

world:
  - mesh: assets/primitives/plane.obj
    material: ground
    transform: {position_m: [20, 0, 0], scale: [80, 80, 1]}
  - mesh: assets/primitives/box.obj            # back wall
    material: concrete
    transform: {position_m: [35, 0, 0], scale: [0.3, 40, 4]}
  - mesh: assets/primitives/box.obj            # left wall
    material: concrete
    transform: {position_m: [18, 12, 0], scale: [34, 0.3, 3]}
  - mesh: assets/primitives/box.obj            # a parked machine
    material: metal
    transform: {position_m: [16, -6, 0], rpy_deg: [0, 0, 20], scale: [4, 2.2, 2.5]}

ego:
  trajectory:
    - {t_s: 0.0, position_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
    - {t_s: 4.0, position_m: [4, 0, 0], rpy_deg: [0, 0, 4]}

sensors:
  radar:
    preset: hugin-a3
    mount: {position_m: [0.5, 0, 1.6], rpy_deg: [0, 0, 0]}
  thermal:
    width_px: 640
    height_px: 512
    hfov_deg: 45
    mount: {position_m: [0.5, 0.05, 1.55]}
  camera:
    width_px: 640
    height_px: 512
    hfov_deg: 60
    mount: {position_m: [0.5, -0.05, 1.55]}

people:
  - model: humanoid
    height_m: 1.78
    action: stand
    position_m: [12, 2, 0]
    heading_deg: 180
  - model: humanoid
    height_m: 1.65
    action: walk
    path:
      - {t_s: 0, position_m: [22, -3, 0]}
      - {t_s: 2, position_m: [22, 1, 0]}
  - model: humanoid
    kind: dummy
    height_m: 1.8
    position_m: [9, -2.5, 0]
    heading_deg: 150
