# Forest, the rig drives along the trail at 1 m/s: one person stands 36 m ahead,
# another walks at 30-34 m.
version: 1
name: forest_far_ego
seed: 402
frames: 40
frame_rate_hz: 10
tags: {environment: forest, motion: ego-motion, visibility: clear, action: far}

world:
  - mesh: assets/environments/forest.glb
    material: ground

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
  - {model: humanoid, height_m: 1.8, action: stand, position_m: [36, 0.5, 0], heading_deg: 180}
  - model: humanoid
    height_m: 1.7
    action: walk
    phase_s: 0.0
    path:
      - {t_s: 0, position_m: [30, -1.5, 0]}
      - {t_s: 3, position_m: [34, -1.5, 0]}
