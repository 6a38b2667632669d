# Car wash hall in water spray, stationary rig at the entrance: a worker stands at 8.5 m
# behind the spray curtain of the wash lane (3-7 m), as in the paper's Fig. 1.
version: 1
name: carwash_spray_stand
seed: 201
frames: 40
frame_rate_hz: 10
tags: {environment: carwash, motion: stationary, visibility: spray, action: stand}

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
  - {model: humanoid, height_m: 1.78, action: stand, position_m: [8.5, 0.3, 0], heading_deg: 180}

particles:
  - type: spray
    box_m: {min: [3, -4, 0], max: [7, 4, 4]}
    density: 1.0
    velocity_mps: [0, 0, -3]
