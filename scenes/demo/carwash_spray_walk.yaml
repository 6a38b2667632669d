# The second demo scene of `radar4d run` (the built-in one is mine_dust_walk.yaml): a car wash hall in water spray, stationary rig at the
# entrance; a worker walks across the lane at 9-10 m, behind the spray curtain (3-7 m), which
# blinds the color camera. It is held out of the scene library on purpose: the shipped model
# (assets/models/default/) was trained on datasets generated from scenes/*.yaml, so this
# scenario is new to it.
version: 1
name: carwash_spray_walk
seed: 601
frames: 40
frame_rate_hz: 10
tags: {environment: carwash, motion: stationary, visibility: spray, action: walk}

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
  - model: humanoid
    height_m: 1.75
    action: walk
    phase_s: 0.3
    path:
      - {t_s: 0, position_m: [9.5, -2.5, 0]}
      - {t_s: 4, position_m: [9.0, 2.5, 0]}

particles:
  - type: spray
    box_m: {min: [3, -4, 0], max: [7, 4, 4]}
    density: 1.0
    velocity_mps: [0, 0, -3]
