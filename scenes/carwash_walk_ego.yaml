# Car wash, the rig drives into the hall at 1 m/s while a worker walks across the bay.
version: 1
name: carwash_walk_ego
seed: 202
frames: 40
frame_rate_hz: 10
tags: {environment: carwash, motion: ego-motion, visibility: clear, action: walk}

world:
  - mesh: assets/environments/carwash.glb
    material: concrete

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
  - model: humanoid
    height_m: 1.72
    action: walk
    phase_s: 0.0
    path:
      - {t_s: 0, position_m: [14, -3, 0]}
      - {t_s: 4.3, position_m: [14, 3, 0]}
