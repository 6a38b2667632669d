# Car wash in mist, stationary rig: one person runs across the hall at 3 m/s, two
# stand and watch.
version: 1
name: carwash_run_group
seed: 204
frames: 40
frame_rate_hz: 10
tags: {environment: carwash, motion: stationary, visibility: mist, action: group}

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
    height_m: 1.8
    action: run
    phase_s: 0.0
    path:
      - {t_s: 0, position_m: [17, -3.5, 0]}
      - {t_s: 2.3, position_m: [17, 3.5, 0]}
  - {model: humanoid, height_m: 1.75, action: stand, position_m: [6, -1, 0], heading_deg: 170}
  - {model: humanoid, height_m: 1.66, action: stand, position_m: [9, 1.1, 0], heading_deg: 190}

particles:
  - type: mist
    box_m: {min: [2, -4, 0], max: [22, 4, 5]}
    density: 1.0
