# Forest in mist, stationary rig: a search party of four (standing, walking, crouching,
# running) 8-20 m along the trail.
version: 1
name: forest_group_mist
seed: 403
frames: 40
frame_rate_hz: 10
tags: {environment: forest, motion: stationary, visibility: mist, action: group}

world:
  - mesh: assets/environments/forest.glb
    material: ground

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
  - {model: humanoid, height_m: 1.75, action: stand, position_m: [10, 1.2, 0], heading_deg: 200}
  - model: humanoid
    height_m: 1.72
    action: walk
    phase_s: 0.3
    path:
      - {t_s: 0, position_m: [18, -1, 0]}
      - {t_s: 6, position_m: [9.6, -1, 0]}
  - {model: humanoid, height_m: 1.7, action: crouch, position_m: [14, 0, 0], heading_deg: 180}
  - model: humanoid
    height_m: 1.84
    action: run
    phase_s: 0.0
    path:
      - {t_s: 0, position_m: [20, 2, 0]}
      - {t_s: 2.5, position_m: [12.5, 2, 0]}

particles:
  - type: mist
    box_m: {min: [3, -10, 0], max: [30, 10, 6]}
    density: 1.0
